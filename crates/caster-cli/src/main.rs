//! The `caster` binary: see `caster --help`.

fn main() {
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let code = caster_cli::run(std::env::args_os(), &mut stdout.lock(), &mut stderr.lock());
    std::process::exit(code);
}
