//! The gait solve's large buffers kept for the next solve in the same process: the trunk equation's points
//! on the half-sample grid (400 bytes a point) and stages 1–2 of the samples that stage 4 reads (2.3 kB a
//! sample), a few megabytes for a walk of a few seconds at 1 ms.
//!
//! Freed at the end of every solve, such buffers went back to the system or not as the C allocator's heuristics
//! decided: glibc returns the top of its heap when more than twice its largest freed block lies free there, so
//! whether a solve's memory came back to the next one depended on what else the process had allocated. When it
//! did not, every 4 kB page of the next solve's buffers met a page fault and the kernel's clearing of the page:
//! measured on one two-step cycle of experiment 1 at 1 ms, 11.0–11.6 ms against 13.5–14.4 ms on one thread,
//! from one extra buffer of 0.5 MB changing which blocks lay at the top of the heap. Kept here, a solve after
//! the first one in a process (a parameter sweep, an FMU instantiated again) reuses them whatever the rest of
//! the process does, and does not write them before the solve does.
//!
//! A pool keeps at most [`MAX_KEPT`] buffers and [`MAX_KEPT_BYTES`] in all, so a long walk's buffers are not
//! held for ever; [`super::release_buffers`] frees them all (a host done with its solves that wants the memory
//! back). It is only ever locked with `try_lock`: a solve that finds it busy (another thread's solve
//! taking a buffer in that instant) allocates anew, and a process forked while another thread held the lock
//! (Python's `multiprocessing`) is not left waiting for a lock that no thread will release.

use std::sync::Mutex;

/// Most buffers a pool keeps.
pub const MAX_KEPT: usize = 8;

/// Most bytes a pool keeps in all (its buffers' capacities): the solve has six pools, so at most 192 MB stay
/// with the process; BipedGait's default walk keeps about 4 MB. A longer walk's larger buffers (a 60 s walk at
/// 1 ms has 48 MB of trunk points) are freed as before.
pub const MAX_KEPT_BYTES: usize = 32 << 20;

/// Buffers of `T` kept between solves (see the module's documentation). `T: Copy`: a kept buffer holds plain
/// values and nothing to release.
pub(crate) struct Pool<T> {
    free: Mutex<Vec<Vec<T>>>,
}

impl<T: Copy> Pool<T> {
    pub(crate) const fn new() -> Self {
        Self {
            free: Mutex::new(Vec::new()),
        }
    }

    /// A buffer of `len` elements whose values are those a previous solve left (or `fill` where it held none):
    /// for a caller that writes every element before it reads one. The smallest kept buffer that holds `len`,
    /// else a new one.
    pub(crate) fn take(&self, len: usize, fill: T) -> Vec<T> {
        let mut v = self.take_with_capacity(len);
        if v.len() >= len {
            v.truncate(len);
        } else {
            v.resize(len, fill);
        }
        v
    }

    /// An empty buffer with room for `capacity` elements: the smallest kept buffer that holds them, else a new
    /// one.
    pub(crate) fn take_empty(&self, capacity: usize) -> Vec<T> {
        let mut v = self.take_with_capacity(capacity);
        v.clear();
        v
    }

    /// The smallest kept buffer with room for `capacity` elements (its old contents in place), else a new
    /// empty one with that room (none taken for no room).
    fn take_with_capacity(&self, capacity: usize) -> Vec<T> {
        if capacity == 0 {
            return Vec::new();
        }
        if let Ok(mut free) = self.free.try_lock() {
            let best = (0..free.len())
                .filter(|&i| free[i].capacity() >= capacity)
                .min_by_key(|&i| free[i].capacity());
            if let Some(i) = best {
                return free.swap_remove(i);
            }
        }
        Vec::with_capacity(capacity)
    }

    /// Keeps `v` for a later [`Pool::take`] if the pool has room for it (else frees it).
    pub(crate) fn give(&self, v: Vec<T>) {
        let bytes = |v: &Vec<T>| v.capacity() * std::mem::size_of::<T>();
        if v.capacity() == 0 {
            return;
        }
        if let Ok(mut free) = self.free.try_lock() {
            let kept: usize = free.iter().map(bytes).sum();
            if free.len() < MAX_KEPT && kept + bytes(&v) <= MAX_KEPT_BYTES {
                free.push(v);
            }
        }
    }

    /// Frees every kept buffer (none if the pool is busy in that instant).
    pub(crate) fn release(&self) {
        if let Ok(mut free) = self.free.try_lock() {
            free.clear();
            free.shrink_to_fit();
        }
    }

    /// The number of buffers kept now (for tests).
    #[cfg(test)]
    pub(crate) fn kept(&self) -> usize {
        self.free.lock().map(|f| f.len()).unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_buffer_comes_back_with_its_values_and_the_limits_hold() {
        let pool = Pool::<u64>::new();
        let mut v = pool.take(4, 7);
        assert_eq!(v, [7; 4]);
        v.copy_from_slice(&[1, 2, 3, 4]);
        let ptr = v.as_ptr();
        pool.give(v);
        assert_eq!(pool.kept(), 1);
        // shorter: the same memory, its first values unwritten; longer than every kept one: a new buffer
        let v = pool.take(3, 0);
        assert_eq!((v.as_ptr(), &v[..]), (ptr, &[1, 2, 3][..]));
        pool.give(v);
        let v = pool.take(6, 9);
        assert_eq!((v, pool.kept()), (vec![9; 6], 1));
        // within a kept buffer's room but beyond its length: its values, the rest filled
        let v = pool.take(2, 0);
        pool.give(v);
        let v = pool.take(4, 8);
        assert_eq!((v.as_ptr(), &v[..]), (ptr, &[1, 2, 8, 8][..]));
        pool.give(v);
        // an empty buffer with room, from the kept one
        let e = pool.take_empty(3);
        assert!(e.is_empty() && e.as_ptr() == ptr);
        assert_eq!(pool.kept(), 0);
        // at most MAX_KEPT buffers, MAX_KEPT_BYTES in all
        for _ in 0..MAX_KEPT + 3 {
            pool.give(Vec::with_capacity(16));
        }
        assert_eq!(pool.kept(), MAX_KEPT);
        let big = Pool::<u8>::new();
        big.give(Vec::with_capacity(MAX_KEPT_BYTES + 1));
        assert_eq!(big.kept(), 0);
        // a busy pool neither blocks nor keeps
        let guard = pool.free.lock().unwrap();
        let fresh = pool.take(2, 5);
        assert_eq!(fresh, [5, 5]);
        pool.give(fresh);
        pool.release();
        drop(guard);
        assert_eq!(pool.kept(), MAX_KEPT);
        pool.release();
        assert_eq!(pool.kept(), 0);
    }
}
