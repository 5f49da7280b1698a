//! How many threads dense linear algebra may use, passed explicitly.
//!
//! faer's kernels take a [`Par`] argument. heliswim never changes faer's
//! process-wide setting (`faer::set_global_parallelism`): two calls running
//! at once (two Python threads with the GIL released, a sweep beside a
//! solve) would otherwise overwrite each other's choice and could leave the
//! process sequential. Instead every factorisation and product asks
//! [`dense`], which answers from two things only:
//!
//! - the rayon pool the caller runs in (`rayon::current_num_threads`): the
//!   CLI's `--threads N` builds the global pool with N threads, and nothing
//!   else is needed for faer to follow;
//! - a per-thread override set by [`sequential`] for the duration of one
//!   closure: the tasks of a sweep, a study or a table build run side by
//!   side on rayon's workers, and each keeps its own dense algebra on its
//!   own thread so that the workers do not oversubscribe the cores.
//!
//! The override is thread-local and restored on return and on unwind, so it
//! cannot leak into another call.

use faer::{Accum, Mat, MatRef, Par};
use std::cell::Cell;

thread_local! {
    static SEQUENTIAL: Cell<bool> = const { Cell::new(false) };
}

/// The parallelism for dense algebra started on this thread now: sequential
/// inside [`sequential`], or inside a pool of one thread; otherwise all the
/// threads of the current rayon pool.
pub fn dense() -> Par {
    let n = rayon::current_num_threads();
    if SEQUENTIAL.with(Cell::get) || n <= 1 {
        Par::Seq
    } else {
        Par::rayon(n)
    }
}

/// The number of threads [`dense`] would use (1 when sequential).
pub fn dense_threads() -> usize {
    match dense() {
        Par::Seq => 1,
        Par::Rayon(n) => n.get(),
    }
}

/// Run `f` with this thread's dense algebra sequential ([`dense`] answers
/// [`Par::Seq`]), restoring the previous state afterwards, also when `f`
/// panics. For tasks that rayon already runs in parallel.
pub fn sequential<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            SEQUENTIAL.with(|s| s.set(self.0));
        }
    }
    let _restore = Restore(SEQUENTIAL.with(|s| s.replace(true)));
    f()
}

/// `A B` with the given parallelism (faer's `*` operator would read the
/// process-wide setting instead).
pub fn product(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut c = Mat::zeros(a.nrows(), b.ncols());
    faer::linalg::matmul::matmul(c.as_mut(), Accum::Replace, a, b, 1.0, par);
    crate::zeroupper();
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequential_is_scoped_to_its_thread_and_restored_on_panic() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            assert_eq!(dense_threads(), 2);
            let (inner, other) = sequential(|| {
                // Another thread started now still sees the pool's width.
                let other =
                    std::thread::scope(|s| s.spawn(|| pool.install(dense_threads)).join().unwrap());
                (dense_threads(), other)
            });
            assert_eq!((inner, other), (1, 2));
            assert_eq!(dense_threads(), 2, "restored on return");
            let r = std::panic::catch_unwind(|| sequential(|| panic!("inside")));
            assert!(r.is_err());
            assert_eq!(dense_threads(), 2, "restored on unwind");
        });
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        assert_eq!(one.install(dense_threads), 1);
    }

    #[test]
    fn product_matches_the_operator() {
        let a = Mat::from_fn(37, 11, |i, j| ((i * 3 + j) as f64 * 0.1).sin());
        let b = Mat::from_fn(11, 5, |i, j| ((i + 7 * j) as f64 * 0.2).cos());
        let want = &a * &b;
        for par in [Par::Seq, Par::rayon(2)] {
            let got = product(a.as_ref(), b.as_ref(), par);
            assert!((&got - &want).norm_max() <= 1e-14 * want.norm_max());
        }
    }
}
