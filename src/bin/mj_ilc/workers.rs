//! Rayon's worker threads, joined before the process exits.
//!
//! Dropping a `rayon::ThreadPool` only tells its threads to stop; they finish on their own while
//! the main thread goes on to `exit`. A worker that made an EGL context current (the video and
//! the stills are rendered on one) then frees glvnd's per-thread state as it ends, while `exit`
//! runs `libEGL.so.1`'s destructor, which frees the same state: a double free that killed about
//! one `mj_ilc render` in 70 with SIGSEGV or SIGABRT after its work was done and its file written.
//! [`Workers::join`] waits for every thread to be gone first. (The renderer now also frees its
//! thread's EGL state when its context goes, which alone removed the crash too: 0 in 400 runs.
//! The join keeps any other library's thread state out of the same race.)

use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

/// A pool whose threads the program started itself, so that it can wait for them.
pub struct Workers {
    pool: rayon::ThreadPool,
    threads: Arc<Mutex<Vec<JoinHandle<()>>>>,
}

impl Workers {
    /// A pool of `n` threads; `n = 0` is a pool of the calling thread alone.
    ///
    /// # Errors
    /// A thread cannot be started (`ulimit -u`, memory): the message is rayon's.
    pub fn new(n: usize) -> Result<Workers, rayon::ThreadPoolBuildError> {
        let threads = Arc::new(Mutex::new(Vec::new()));
        let pool = if n == 0 {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .use_current_thread()
                .build()?
        } else {
            let started = Arc::clone(&threads);
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .spawn_handler(move |thread| {
                    let mut builder = std::thread::Builder::new();
                    if let Some(name) = thread.name() {
                        builder = builder.name(name.to_owned());
                    }
                    if let Some(size) = thread.stack_size() {
                        builder = builder.stack_size(size);
                    }
                    let handle = builder.spawn(|| thread.run())?;
                    started
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner)
                        .push(handle);
                    Ok(())
                })
                .build()?
        };
        Ok(Workers { pool, threads })
    }

    /// Runs `op` in the pool (as `rayon::ThreadPool::install`).
    pub fn install<R: Send>(&self, op: impl FnOnce() -> R + Send) -> R {
        self.pool.install(op)
    }

    /// Stops the pool and waits until each of its threads has ended, thread-local destructors and
    /// all. A thread that panicked has ended too; its panic was reported where it happened.
    pub fn join(self) {
        drop(self.pool);
        let threads =
            std::mem::take(&mut *self.threads.lock().unwrap_or_else(PoisonError::into_inner));
        for thread in threads {
            let _ = thread.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Counts the thread-local values dropped: a thread's state freed as it ends, like glvnd's.
    static ENDED: AtomicUsize = AtomicUsize::new(0);

    struct State;

    impl Drop for State {
        fn drop(&mut self) {
            // Long enough that a thread still ending would be seen unfinished without the join.
            std::thread::sleep(std::time::Duration::from_millis(50));
            ENDED.fetch_add(1, Ordering::SeqCst);
        }
    }

    thread_local! {
        static STATE: std::cell::RefCell<Option<State>> = const { std::cell::RefCell::new(None) };
    }

    #[test]
    fn join_returns_once_every_thread_has_run_its_destructors() {
        let n = 3;
        let workers = Workers::new(n).unwrap();
        let made = workers
            .pool
            .broadcast(|_| STATE.with(|s| *s.borrow_mut() = Some(State)));
        assert_eq!(made.len(), n);
        assert_eq!(ENDED.load(Ordering::SeqCst), 0);
        workers.join();
        assert_eq!(ENDED.load(Ordering::SeqCst), n);
    }
}
