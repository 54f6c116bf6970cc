//! The `--threads` pool of the commands that evaluate many designs or limbs (`optimise`,
//! `population`, `sweep`): their outputs do not depend on it.

use crate::Failure;

/// Build the rayon pool of `--threads` (none: the global pool).
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<Option<rayon::ThreadPool>, Failure> {
    match threads {
        None => Ok(None),
        Some(0) => Err(Failure::Input(
            "--threads = 0: give at least 1 thread".into(),
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| Failure::Output(anyhow::anyhow!("cannot start {n} threads: {e}"))),
    }
}

/// Run `f` on `pool` (none: the global pool).
pub(crate) fn in_pool<T: Send>(
    pool: Option<&rayon::ThreadPool>,
    f: impl FnOnce() -> T + Send,
) -> T {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}
