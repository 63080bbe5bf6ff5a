//! Rendering on a thread of its own, joined before the work returns.
//!
//! A thread that made an EGL context current holds glvnd's per-thread state until it ends. A
//! rayon worker ends when the process exits, while `exit` runs `libEGL.so.1`'s destructor, which
//! frees the same state: a double free, seen as SIGSEGV or SIGABRT after the work was done and its
//! file written (about one `mj_ilc render` in 70, in the core dumps `rendering.md` records). Two
//! things keep it away: [`super::GlContext`]'s drop frees the thread's EGL state once no context is
//! left current on it, and this crate renders its videos and stills on a thread it starts and
//! joins ([`on_own_thread`]), so no worker of a caller's pool ever holds EGL state.

/// Runs `work` on a new thread and waits until that thread has ended, its thread-local
/// destructors (EGL's among them) included: a native join, which returns only once the thread is
/// gone. A panic in `work` is passed on to the caller.
///
/// # Errors
/// No thread can be started (`ulimit -u`, memory): the operating system's error.
pub fn on_own_thread<T: Send>(work: impl FnOnce() -> T + Send) -> std::io::Result<T> {
    std::thread::scope(|scope| {
        let handle = std::thread::Builder::new()
            .name("mj_ilc-render".into())
            .spawn_scoped(scope, work)?;
        match handle.join() {
            Ok(value) => Ok(value),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::on_own_thread;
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

    /// When the work returns, its thread's thread-local destructors have run: the state a
    /// renderer leaves on its thread is gone before the caller goes on (or exits).
    #[test]
    fn the_work_returns_once_its_thread_has_run_its_destructors() {
        let before = ENDED.load(Ordering::SeqCst);
        let answer = on_own_thread(|| {
            STATE.with(|s| *s.borrow_mut() = Some(State));
            42
        })
        .unwrap();
        assert_eq!(answer, 42);
        assert_eq!(ENDED.load(Ordering::SeqCst), before + 1);
    }
}
