fn main() {
    println!("cargo::rerun-if-changed=src/importer/logger.c");
    cc::Build::new()
        .file("src/importer/logger.c")
        .warnings(true)
        .compile("bench_fmi2_logger");
}
