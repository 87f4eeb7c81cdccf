//! The full criterion evaluation (the report's tables and figure). Slow: run on demand with
//! `cargo test --release --test criterion_evaluation -- --ignored --nocapture`; it writes into
//! `target/criterion-evaluation/`.

#[test]
#[ignore = "full evaluation, about a minute; run on demand"]
fn full_evaluation_writes_tables_and_figure() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("criterion-evaluation");
    let section = sphmoments::study::criterion_evaluation::run(&dir).unwrap();
    println!("{}", section.to_markdown());
    for f in [
        "criterion_surface.csv",
        "criterion_sweep.csv",
        "criterion_resolution.csv",
        "criterion_flags.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
}
