//! What the examples share: their one optional argument.

/// The first command-line argument parsed as `T`, or `default` when there is none.
///
/// # Errors
/// If the argument does not parse.
pub fn first_arg<T: std::str::FromStr>(default: T) -> Result<T, T::Err> {
    std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()
        .map(|v| v.unwrap_or(default))
}
