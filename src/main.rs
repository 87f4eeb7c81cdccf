//! The `sphmoments` command-line tool; everything lives in [`sphmoments::cli`].

fn main() -> std::process::ExitCode {
    sphmoments::cli::run(std::env::args_os())
}
