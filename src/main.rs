fn main() -> std::process::ExitCode {
    hst::cli::main()
}
