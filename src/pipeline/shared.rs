//! A value shared by the units of a run that need it: built by whichever thread asks first,
//! and dropped once the last of those units is done, so that a run holds the objects of the
//! units in flight rather than of every unit it has seen.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use crate::error::Error;

/// A lazily built value with a count of the units that still need it. A failure is kept, like a
/// value, and given to every unit that asks ([`Error::Shared`] wraps it for each).
pub(crate) struct Shared<T> {
    value: Mutex<Option<Result<Arc<T>, Arc<Error>>>>,
    users: AtomicUsize,
}

impl<T> Shared<T> {
    /// An empty slot that `users` units will ask for (and then [`release`](Self::release)).
    pub(crate) fn new(users: usize) -> Self {
        Self { value: Mutex::new(None), users: AtomicUsize::new(users) }
    }

    /// The value, built by `init` if no unit has built it yet (or since it was dropped: a unit
    /// beyond the count gets it rebuilt, the same as before, only later). Callers asking while
    /// it is being built wait for it.
    pub(crate) fn get(&self, init: impl FnOnce() -> Result<T, Error>) -> Result<Arc<T>, Error> {
        let mut value = self.value.lock().unwrap_or_else(PoisonError::into_inner);
        let value = value.get_or_insert_with(|| init().map(Arc::new).map_err(Arc::new));
        value.clone().map_err(Error::Shared)
    }

    /// One unit that needed the value is done; after the last, the slot lets go of it (units
    /// still holding it keep it alive until they drop it).
    pub(crate) fn release(&self) {
        let last = self
            .users
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| n.checked_sub(1))
            .is_ok_and(|before| before == 1);
        if last {
            *self.value.lock().unwrap_or_else(PoisonError::into_inner) = None;
        }
    }

    /// Whether the slot holds a value (built and not yet dropped).
    #[cfg(test)]
    fn holds(&self) -> bool {
        self.value.lock().unwrap_or_else(PoisonError::into_inner).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Built once for its users, dropped after the last release, rebuilt if asked again.
    #[test]
    fn built_once_dropped_after_the_last_user() {
        let builds = AtomicUsize::new(0);
        let build = || {
            builds.fetch_add(1, Ordering::Relaxed);
            Ok::<_, Error>(vec![1.0; 4])
        };
        let slot = Shared::new(2);
        assert!(!slot.holds());
        let a = slot.get(build).unwrap();
        let b = slot.get(build).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(builds.load(Ordering::Relaxed), 1);
        slot.release();
        assert!(slot.holds());
        slot.release();
        assert!(!slot.holds());
        assert_eq!(*a, vec![1.0; 4], "a unit's handle outlives the slot's");
        slot.release();
        assert_eq!(*slot.get(build).unwrap(), vec![1.0; 4]);
        assert_eq!(builds.load(Ordering::Relaxed), 2);
    }

    /// A failure is kept and given to every caller, built once: the same error, not a copy.
    #[test]
    fn a_failure_is_kept_and_shared() {
        let slot: Shared<u8> = Shared::new(1);
        let builds = AtomicUsize::new(0);
        let fail = || {
            builds.fetch_add(1, Ordering::Relaxed);
            Err(Error::Content("no such mesh".into()))
        };
        let (Err(Error::Shared(a)), Err(Error::Shared(b))) = (slot.get(fail), slot.get(fail))
        else {
            panic!("a failure is shared");
        };
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(a.to_string(), "no such mesh");
        assert_eq!(builds.load(Ordering::Relaxed), 1);
    }

    /// Threads asking together get one value, built once.
    #[test]
    fn threads_asking_together_share_one_build() {
        let builds = AtomicUsize::new(0);
        let slot = Shared::new(8);
        std::thread::scope(|scope| {
            for _ in 0..8 {
                scope.spawn(|| {
                    let v = slot
                        .get(|| {
                            builds.fetch_add(1, Ordering::Relaxed);
                            std::thread::sleep(std::time::Duration::from_millis(20));
                            Ok::<_, Error>(7)
                        })
                        .unwrap();
                    assert_eq!(*v, 7);
                    slot.release();
                });
            }
        });
        assert_eq!(builds.load(Ordering::Relaxed), 1);
        assert!(!slot.holds());
    }
}
