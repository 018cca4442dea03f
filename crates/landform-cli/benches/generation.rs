//! Criterion benchmarks, side by side in one run: Landform's fBm grid against the `noise` and
//! `libnoise` crates (issue: 8 octaves, 1024x1024, one thread), and the default world per point
//! on all cores. `landform bench` prints the same comparison as a
//! table of ratios. The peers are built in by the `peers` feature, which this bench requires:
//! `cargo bench -p landform-cli --features peers`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use landform::simd::Kernel;
use landform::{World, WorldConfig};
use landform_cli::bench::{
    baseline_erosion, bench_settings, build_mesh, default_world_grid, erosion_field,
    landform_erosion, landform_grid, landform_rows, mesh_grid,
};
use landform_cli::erosion_baseline::LagueErosion;
use landform_cli::peers::{libnoise_grid, noise_rs_grid};
use std::hint::black_box;

const SIZE: usize = 1024;

fn fbm_grid(c: &mut Criterion) {
    let mut group = c.benchmark_group("fbm_8_octaves_1024x1024_one_thread");
    group.sample_size(10);
    group.throughput(Throughput::Elements((SIZE * SIZE) as u64));
    group.bench_function("noise_fbm_perlin", |b| {
        b.iter(|| black_box(noise_rs_grid(SIZE, &bench_settings())))
    });
    group.bench_function("libnoise_improved_fbm", |b| {
        b.iter(|| black_box(libnoise_grid(SIZE, &bench_settings())))
    });
    for kernel in Kernel::available() {
        group.bench_function(format!("landform_grid_{}", kernel.name()), |b| {
            b.iter(|| black_box(landform_grid(SIZE, kernel)));
        });
        group.bench_function(format!("landform_rows_{}", kernel.name()), |b| {
            b.iter(|| black_box(landform_rows(SIZE, kernel)));
        });
    }
    group.finish();
}

fn default_world(c: &mut Criterion) {
    let world = World::new(&WorldConfig::preset("default").unwrap()).unwrap();
    let mut group = c.benchmark_group("default_world_1024x1024_all_cores");
    group.sample_size(10);
    group.throughput(Throughput::Elements((SIZE * SIZE) as u64));
    group.bench_function("generate", |b| {
        b.iter(|| black_box(default_world_grid(&world, SIZE)))
    });
    group.finish();
}

fn erosion(c: &mut Criterion) {
    let (config, field) = erosion_field(SIZE);
    let droplets = (SIZE * SIZE) as u64;
    let baseline = LagueErosion::new(SIZE, Default::default());
    let mut group = c.benchmark_group("erosion_1m_droplets_1024x1024");
    group.sample_size(10);
    group.throughput(Throughput::Elements(droplets));
    group.bench_function("erosion_cs_port_one_thread", |b| {
        b.iter(|| black_box(baseline_erosion(&baseline, &field, &config, droplets)));
    });
    group.bench_function("landform_all_cores", |b| {
        b.iter(|| black_box(landform_erosion(&field, &config, droplets)));
    });
    group.finish();
}

fn mesh(c: &mut Criterion) {
    let (grid, colours) = mesh_grid(SIZE + 1);
    let mut group = c.benchmark_group("mesh_1025x1025");
    group.sample_size(10);
    group.bench_function("build_all_cores", |b| {
        b.iter(|| black_box(build_mesh(&grid, &colours)))
    });
    let mesh = build_mesh(&grid, &colours);
    let path = std::env::temp_dir().join("landform-criterion.glb");
    landform_io::write_glb(&path, &mesh, "bench").unwrap();
    group.throughput(Throughput::Bytes(std::fs::metadata(&path).unwrap().len()));
    group.bench_function("write_glb", |b| {
        b.iter(|| landform_io::write_glb(&path, &mesh, "bench").unwrap());
    });
    group.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, fbm_grid, default_world, erosion, mesh);
criterion_main!(benches);
