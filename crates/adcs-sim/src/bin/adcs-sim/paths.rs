//! Checks of the output paths before anything runs: a path that cannot be written, is a directory or
//! a pipe, or is one of the inputs (the scenario file, the log being recovered) is an invalid argument,
//! refused with a message naming the argument.

use std::fs::{Metadata, OpenOptions};
use std::path::Path;

/// Whether two existing files are the same file (same device and inode: also through links).
fn same_file(a: &Metadata, b: &Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

/// Checks that `out` (given as `flag`) can be written and is none of `inputs`. Creates the missing
/// parent directories (the writer would); leaves no file behind that was not there.
pub fn check_output(flag: &str, out: &Path, inputs: &[&Path]) -> Result<(), String> {
    let shown = out.display();
    let existing = std::fs::metadata(out).ok();
    if let Some(m) = &existing {
        use std::os::unix::fs::FileTypeExt;
        let t = m.file_type();
        if t.is_dir() {
            return Err(format!("{flag} {shown}: is a directory; give a file path"));
        }
        if t.is_fifo() || t.is_socket() {
            return Err(format!(
                "{flag} {shown}: is a pipe or socket; the output needs a seekable file"
            ));
        }
        for input in inputs {
            if std::fs::metadata(input).is_ok_and(|i| same_file(m, &i)) {
                return Err(format!(
                    "{flag} {shown}: is the input {}; refusing to overwrite it",
                    input.display()
                ));
            }
        }
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{flag} {shown}: cannot create its directory: {e}"))?;
    }
    // Opened for writing without truncation, so an existing file is left as it is.
    OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(out)
        .map_err(|e| format!("{flag} {shown}: cannot be written: {e}"))?;
    if existing.is_none() {
        // What was created is the file a (dangling) symbolic link points to, not the link: remove that,
        // so the link stays a link and the writer follows it.
        let created = std::fs::canonicalize(out).unwrap_or_else(|_| out.to_path_buf());
        let _ = std::fs::remove_file(created);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("adcs-paths-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn writable_paths_pass_and_leave_nothing_behind() {
        let d = dir("ok");
        let fresh = d.join("sub/dir/a.mcap");
        check_output("--out", &fresh, &[]).unwrap();
        assert!(!fresh.exists());
        let old = d.join("old.mcap");
        std::fs::write(&old, b"keep").unwrap();
        check_output("--out", &old, &[]).unwrap();
        assert_eq!(std::fs::read(&old).unwrap(), b"keep");
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_dangling_link_stays_a_link_and_its_target_is_not_left_behind() {
        let d = dir("link");
        std::fs::create_dir_all(d.join("real")).unwrap();
        let link = d.join("link.csv");
        std::os::unix::fs::symlink("real/t.csv", &link).unwrap();
        check_output("--csv", &link, &[]).unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(!d.join("real/t.csv").exists());
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn directories_inputs_and_unwritable_paths_are_refused_by_name() {
        let d = dir("bad");
        let sc = d.join("s.toml");
        std::fs::write(&sc, b"x").unwrap();
        let link = d.join("link.mcap");
        std::fs::hard_link(&sc, &link).unwrap();
        let cases: [(&Path, &str); 5] = [
            (&d, "is a directory"),
            (&sc, "is the input"),
            (&link, "is the input"),
            (
                Path::new("/proc/version/x.mcap"),
                "cannot create its directory",
            ),
            (Path::new("/proc/no-such-file.mcap"), "cannot be written"),
        ];
        for (p, what) in cases {
            let e = check_output("--out", p, &[&sc]).unwrap_err();
            assert!(
                e.starts_with("--out ") && e.contains(what),
                "{}: {e}",
                p.display()
            );
        }
        assert_eq!(std::fs::read(&sc).unwrap(), b"x");
        std::fs::remove_dir_all(d).ok();
    }
}
