//! Every file xval writes or reads goes through here, so that no file is ever lost and no read
//! hangs (issue 16 §2).
//!
//! Writing ([`write_atomically`]):
//! - a path that is a **symlink** is written through to its target (the link stays a link);
//! - a path that is **not a regular file** (a device such as `/dev/null`, a FIFO, a pipe behind
//!   `/dev/stdout`) is written to directly, never replaced by a regular file;
//! - a **regular file** (or a new one) is written to a temporary file beside it and renamed over
//!   it, so an interrupted write never leaves half a file. Temporary and probe names are unique
//!   per process and per call (`.NAME.PID.N.tmp`): many processes (Slurm array tasks) and
//!   threads may write into one directory at once.
//!
//! Reading ([`read_capped`]): at most [`READ_CAP`] bytes (1 MiB) are read from any file, regular
//! or not, so `--scenario /dev/zero` or a 48 MB file fails at once, naming the cap.
//!
//! Outputs are checked before the work ([`check_output`], [`prepare_dir`]) and against the
//! command's inputs and other outputs ([`distinct`]). A directory xval fills (the report's)
//! keeps a manifest of what xval wrote there ([`MANIFEST`]), so that files of an older report
//! are removed — only those — once the new ones are complete ([`replace_manifest`]).

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, Read, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The most bytes xval reads from a scenario, system or shard-free input file: 1 MiB. The
/// largest file in `examples/` is a few kB; a file larger than this is a mistake (or
/// `/dev/zero`), and reading it whole would swallow memory.
pub const READ_CAP: u64 = 1 << 20;

/// The name of the manifest xval keeps in a directory it fills: the relative paths of the
/// files it wrote there, one a line.
pub const MANIFEST: &str = ".xval-manifest";

/// Why a file (of a report, a CSV, a scenario, a shard, a baseline) could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    pub path: PathBuf,
    #[source]
    pub source: io::Error,
}

impl WriteError {
    /// The path as given is wrong — a directory where a file is wanted, a parent that is a file
    /// or is missing, a symlink loop, an output that is also an input — rather than the system
    /// failing to write a right one (a full disk, a permission, an I/O error). xval's own
    /// refusals are the `io::Error::other` errors of this module; the system's carry a kind.
    pub fn is_wrong_path(&self) -> bool {
        use io::ErrorKind::{InvalidFilename, IsADirectory, NotADirectory, NotFound, Other};
        matches!(
            self.source.kind(),
            Other | NotFound | NotADirectory | IsADirectory | InvalidFilename
        )
    }

    fn new(path: &Path, source: io::Error) -> Self {
        WriteError {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// A name no other process, thread or call uses: `.NAME.PID.N.SUFFIX` beside `path`.
fn unique_sibling(path: &Path, suffix: &str) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let n = CALLS.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map_or_else(|| "xval".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.{n}.{suffix}", std::process::id()))
}

/// The most symlinks followed from one path (Linux's own limit is 40).
const MAX_LINKS: usize = 40;

/// Writes `content` to `path` so that nothing is lost: through a symlink to its target, directly
/// into a device or FIFO, and into a regular file via a unique temporary file beside it and a
/// rename (a failed write removes its temporary file and leaves the old file as it was).
pub fn write_atomically(path: &Path, content: &str) -> Result<(), WriteError> {
    write_following(path, content.as_bytes(), 0).map_err(|e| WriteError::new(path, e))
}

fn write_following(path: &Path, content: &[u8], links: usize) -> io::Result<()> {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            if links >= MAX_LINKS {
                return Err(io::Error::other("too many levels of symbolic links"));
            }
            match fs::metadata(path) {
                // A link to a regular file: replace the target, keep the link.
                Ok(target) if target.is_file() => {
                    write_following(&fs::canonicalize(path)?, content, links + 1)
                }
                // A link to a device or a pipe (`/dev/stdout`): the kernel follows it.
                Ok(target) if !target.is_dir() => write_directly(path, content),
                Ok(_) => Err(io::Error::other("it is a directory")),
                // A dangling link: create its target.
                Err(_) => {
                    let target = fs::read_link(path)?;
                    let target = match path.parent() {
                        Some(dir) if target.is_relative() => dir.join(target),
                        _ => target,
                    };
                    write_following(&target, content, links + 1)
                }
            }
        }
        Ok(meta) if meta.is_dir() => Err(io::Error::other("it is a directory")),
        Ok(meta) if !meta.is_file() => write_directly(path, content),
        Ok(_) => write_replacing(path, content),
        Err(e) if e.kind() == io::ErrorKind::NotFound => write_replacing(path, content),
        Err(e) => Err(e),
    }
}

/// Writes into an existing non-regular file (device, FIFO): opened for writing, never created
/// or replaced.
fn write_directly(path: &Path, content: &[u8]) -> io::Result<()> {
    let mut file = fs::OpenOptions::new().write(true).open(path)?;
    file.write_all(content)?;
    file.flush()
}

/// A regular file: a unique temporary file beside it, then a rename over it.
fn write_replacing(path: &Path, content: &[u8]) -> io::Result<()> {
    let tmp = unique_sibling(path, "tmp");
    let written = (|| {
        let mut file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        file.write_all(content)?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// Creates `dir` if needed and checks that a file can be written in it (a probe file of a
/// unique name, removed again): before the work whose results go there, not after.
pub fn prepare_dir(dir: &Path) -> Result<(), WriteError> {
    let fail = |source| WriteError::new(dir, source);
    if dir.exists() && !dir.is_dir() {
        return Err(fail(io::Error::other("it is a file, not a directory")));
    }
    fs::create_dir_all(dir).map_err(fail)?;
    let probe = unique_sibling(&dir.join("xval-probe"), "probe");
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(fail)?;
    fs::remove_file(&probe).map_err(fail)
}

/// Checks, before the work, that the output file `path` can be written: an existing device or
/// FIFO can be opened for writing; otherwise its directory is prepared ([`prepare_dir`]).
pub fn check_output(path: &Path) -> Result<(), WriteError> {
    match fs::metadata(path) {
        Ok(meta) if meta.is_dir() => {
            Err(WriteError::new(path, io::Error::other("it is a directory")))
        }
        Ok(meta) if !meta.is_file() => {
            if meta.file_type().is_fifo() {
                // Opening a FIFO blocks until a reader comes: it is written when the work is done.
                return Ok(());
            }
            fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map(drop)
                .map_err(|e| WriteError::new(path, e))
        }
        _ => {
            let target = fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
            prepare_dir(parent_dir(&target))
        }
    }
}

/// The directory a file `path` goes into (`.` for a bare file name).
pub fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Reads the text of `path`, at most [`READ_CAP`] bytes, from a regular file or not.
pub fn read_capped(path: &Path) -> io::Result<String> {
    let file = fs::File::open(path)?;
    if file.metadata()?.is_dir() {
        return Err(io::Error::other("it is a directory"));
    }
    let mut bytes = Vec::new();
    file.take(READ_CAP + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > READ_CAP {
        return Err(io::Error::other(format!(
            "larger than the {} MiB cap on files xval reads",
            READ_CAP >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|_| io::Error::other("not UTF-8 text"))
}

/// A path as the file system names it: canonical when it exists, else its directory's
/// canonical path joined with its name (so `./a.csv` and `a.csv` are one file).
fn canonical(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    let dir = fs::canonicalize(parent_dir(path)).unwrap_or_else(|_| parent_dir(path).into());
    match path.file_name() {
        Some(name) => dir.join(name),
        None => dir,
    }
}

/// True for a path that exists and is not a regular file (a device or a FIFO, written to
/// directly): two outputs into `/dev/null` lose nothing.
fn is_special(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Refuses an output that is one of the command's inputs or another of its outputs.
/// `inputs` and `outputs` are `(flag, path)`; the error names both flags and the path.
pub fn distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<(), String> {
    for (k, (flag, path)) in outputs.iter().enumerate() {
        if is_special(path) {
            continue;
        }
        let key = canonical(path);
        let others = inputs
            .iter()
            .map(|(f, p)| (f, p, "input"))
            .chain(outputs[..k].iter().map(|(f, p)| (f, p, "output")));
        for (other, other_path, role) in others {
            if canonical(other_path) == key {
                return Err(format!(
                    "{flag} {}: it is the {role} of {other} too; refusing to overwrite it",
                    path.display()
                ));
            }
        }
    }
    Ok(())
}

/// A relative path inside the directory it is listed in (no `..`, not absolute).
fn is_inside(name: &str) -> bool {
    let path = Path::new(name);
    !name.is_empty() && path.components().all(|c| matches!(c, Component::Normal(_)))
}

/// The files an earlier run listed in `dir`'s manifest, or `None` without one.
pub fn read_manifest(dir: &Path) -> Option<BTreeSet<String>> {
    let text = read_capped(&dir.join(MANIFEST)).ok()?;
    Some(
        text.lines()
            .filter(|l| is_inside(l))
            .map(str::to_string)
            .collect(),
    )
}

/// After the files `written` (relative to `dir`) are complete: removes each file of `old` (what
/// xval wrote there before) that is not among them, removes directories that left empty, and
/// writes the new manifest. Files xval did not write are never touched.
pub fn replace_manifest(
    dir: &Path,
    old: &BTreeSet<String>,
    written: &[String],
) -> Result<(), WriteError> {
    let new: BTreeSet<&str> = written.iter().map(String::as_str).collect();
    for stale in old
        .iter()
        .filter(|n| !new.contains(n.as_str()) && is_inside(n))
    {
        let path = dir.join(stale);
        if fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
            fs::remove_file(&path).map_err(|e| WriteError::new(&path, e))?;
            // Its directory, if that left it empty (`csv/`); a non-empty one stays.
            if let Some(parent) = Path::new(stale)
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
            {
                let _ = fs::remove_dir(dir.join(parent));
            }
        }
    }
    let mut text = String::new();
    for name in &new {
        text.push_str(name);
        text.push('\n');
    }
    write_atomically(&dir.join(MANIFEST), &text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::symlink;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("xval-files-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = scratch("link");
        fs::write(dir.join("target.csv"), "old").unwrap();
        symlink("target.csv", dir.join("link.csv")).unwrap();
        write_atomically(&dir.join("link.csv"), "new").unwrap();
        assert!(
            fs::symlink_metadata(dir.join("link.csv"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(dir.join("target.csv")).unwrap(), "new");
        // A dangling link creates its target.
        symlink("made.csv", dir.join("dangling.csv")).unwrap();
        write_atomically(&dir.join("dangling.csv"), "made").unwrap();
        assert_eq!(fs::read_to_string(dir.join("made.csv")).unwrap(), "made");
        assert!(
            fs::symlink_metadata(dir.join("dangling.csv"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_fifo_is_written_to_never_replaced() {
        // A FIFO of its own, not /dev/null: were this guard broken, the test must not replace
        // a device of the machine it runs on (as root it could).
        let dir = scratch("fifo");
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
        };
        write_atomically(&fifo, "through the pipe").unwrap();
        let kind = fs::symlink_metadata(&fifo).unwrap().file_type();
        // Checked before joining the reader: a replaced FIFO would leave it blocked.
        assert!(kind.is_fifo(), "the FIFO was replaced by a regular file");
        assert_eq!(reader.join().unwrap(), "through the pipe");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn many_threads_write_into_one_directory_at_once() {
        // Eight Slurm array tasks once probed one directory with one probe name and removed
        // each other's probe: every name here is unique per process and per call.
        let dir = scratch("threads");
        std::thread::scope(|s| {
            for t in 0..16 {
                let dir = &dir;
                s.spawn(move || {
                    for k in 0..50 {
                        prepare_dir(dir).unwrap();
                        write_atomically(&dir.join(format!("own-{t}.txt")), &format!("{t}:{k}"))
                            .unwrap();
                        write_atomically(&dir.join("shared.txt"), &format!("{t}:{k}")).unwrap();
                    }
                });
            }
        });
        let mut names: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names.len(),
            17,
            "no temporary or probe file left: {names:?}"
        );
        for t in 0..16 {
            assert_eq!(
                fs::read_to_string(dir.join(format!("own-{t}.txt"))).unwrap(),
                format!("{t}:49")
            );
        }
        let shared = fs::read_to_string(dir.join("shared.txt")).unwrap();
        assert!(
            shared.ends_with(":49"),
            "a whole last write, not a mix: {shared}"
        );
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn reading_stops_at_the_cap() {
        let e = read_capped(Path::new("/dev/zero")).unwrap_err();
        assert!(e.to_string().contains("1 MiB"), "{e}");
        let dir = scratch("cap");
        let big = dir.join("big.toml");
        fs::write(&big, vec![b'#'; READ_CAP as usize + 1]).unwrap();
        assert!(read_capped(&big).is_err());
        fs::write(&big, vec![b'#'; READ_CAP as usize]).unwrap();
        assert_eq!(read_capped(&big).unwrap().len(), READ_CAP as usize);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_output_may_be_neither_an_input_nor_another_output() {
        let dir = scratch("distinct");
        let a = dir.join("a.toml");
        fs::write(&a, "").unwrap();
        let same = dir.join(".").join("a.toml");
        let e = distinct(&[("--scenario", &a)], &[("--csv", &same)]).unwrap_err();
        assert!(e.contains("--csv") && e.contains("--scenario"), "{e}");
        let b = dir.join("b.csv");
        let e = distinct(&[], &[("--csv", &b), ("--save-scenario", &b)]).unwrap_err();
        assert!(e.contains("--save-scenario") && e.contains("--csv"), "{e}");
        distinct(&[("--scenario", &a)], &[("--csv", &b)]).unwrap();
        let null = Path::new("/dev/null");
        distinct(&[], &[("--csv", null), ("--save-scenario", null)]).unwrap();
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_manifest_removes_only_what_xval_wrote_before() {
        let dir = scratch("manifest");
        fs::create_dir_all(dir.join("csv")).unwrap();
        for name in ["index.html", "csv/old.csv", "mine.txt"] {
            fs::write(dir.join(name), "x").unwrap();
        }
        let old: BTreeSet<String> = ["index.html", "csv/old.csv", "../escape"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        replace_manifest(&dir, &old, &["index.html".to_string()]).unwrap();
        assert!(dir.join("index.html").exists());
        assert!(
            !dir.join("csv").exists(),
            "the stale CSV and its empty directory"
        );
        assert!(
            dir.join("mine.txt").exists(),
            "a file xval did not write stays"
        );
        assert_eq!(
            read_manifest(&dir).unwrap().into_iter().collect::<Vec<_>>(),
            ["index.html"]
        );
        let _ = fs::remove_dir_all(&dir);
    }
}
