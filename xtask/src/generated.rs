//! The generated sources are current: each generator under `crate/core/gen/` (plain Python 3, no packages),
//! run into `target/`, reproduces its committed file byte for byte. A change to a generator, or a hand
//! edit of its output, fails here until the generator is run again.

#[cfg(test)]
mod tests {
    use crate::root;
    use std::process::Command;

    /// Runs `generator` with an output path under target/ and compares what it wrote with `committed`.
    fn reproduces(generator: &str, committed: &str) {
        let root = root();
        let dir = root.join("target/generated-check");
        std::fs::create_dir_all(&dir).expect("target/ is writable");
        let out = dir.join(std::path::Path::new(committed).file_name().expect("a file name"));
        let status = Command::new("python3")
            .arg(root.join(generator))
            .arg(&out)
            .env("PYTHONDONTWRITEBYTECODE", "1")
            .current_dir(&root)
            .output()
            .unwrap_or_else(|e| panic!("cannot run python3 for {generator}: {e} (Python 3 is needed)"));
        assert!(status.status.success(), "{generator} failed:\n{}", String::from_utf8_lossy(&status.stderr));
        let fresh = std::fs::read_to_string(&out).expect("the generator wrote its file");
        let kept = std::fs::read_to_string(root.join(committed)).expect("the committed file");
        assert!(
            fresh == kept,
            "{committed} is not what {generator} writes: run `python3 {generator}` from the repository root"
        );
    }

    #[test]
    fn the_closed_form_dynamics_are_what_their_generator_writes() {
        reproduces("crate/core/gen/closed_form_dynamics.py", "crate/core/src/model/closed_form.rs");
    }

    #[test]
    fn the_unrolled_cholesky_factor_is_what_its_generator_writes() {
        reproduces("crate/core/gen/cholesky.py", "crate/core/src/model/cholesky_unrolled.rs");
    }
}
