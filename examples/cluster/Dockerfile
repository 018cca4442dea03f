# The `landform` command in a small image, for the Indexed Job (build at the repository root:
# docker build -t landform -f examples/cluster/Dockerfile .).
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p landform-cli

FROM debian:bookworm-slim
COPY --from=build /src/target/release/landform /usr/local/bin/landform
WORKDIR /data
ENTRYPOINT []
