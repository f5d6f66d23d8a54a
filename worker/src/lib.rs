//! The worker's exports: `alloc` a buffer for a job's UTF-8 text, `run` it
//! (the answer's bytes, or the error's text, are left in a buffer of its own:
//! `answer_ptr` and `answer_len`), and `dealloc` what was allocated.
//! `web/worker.js` drives them. The worker keeps its ensembles' shards between
//! jobs (`cells::Worker`).

use std::cell::RefCell;

use chaplygin_sleigh::sim::explore::cells::Worker;

thread_local! {
    /// The last answer, kept until the next job.
    static ANSWER: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static WORKER: RefCell<Option<Worker>> = const { RefCell::new(None) };
}

/// A buffer of `len` bytes for the caller to write a job into.
#[unsafe(no_mangle)]
pub extern "C" fn alloc(len: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len.max(1));
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}

/// Frees a buffer `alloc` gave.
///
/// # Safety
/// `ptr` and `len` are what `alloc` was called with and returned.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dealloc(ptr: *mut u8, len: usize) {
    drop(unsafe { Vec::from_raw_parts(ptr, 0, len.max(1)) });
}

/// Runs the job of `len` bytes at `ptr` (a `cells::Job` as JSON); its answer
/// is then at `answer_ptr()`, `answer_len()` bytes. Returns 0, or 1 when the
/// job failed and the answer is why, in UTF-8.
///
/// # Safety
/// `ptr` points at `len` initialised bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn run(ptr: *const u8, len: usize) -> u32 {
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    let answer = match std::str::from_utf8(bytes) {
        Ok(job) => WORKER.with(|w| w.borrow_mut().get_or_insert_with(Worker::default).run(job)),
        Err(e) => Err(format!("the job is not UTF-8: {e}")),
    };
    let (status, bytes) = match answer {
        Ok(b) => (0, b),
        Err(why) => (1, why.into_bytes()),
    };
    ANSWER.with(|a| *a.borrow_mut() = bytes);
    status
}

#[unsafe(no_mangle)]
pub extern "C" fn answer_ptr() -> *const u8 {
    ANSWER.with(|a| a.borrow().as_ptr())
}

#[unsafe(no_mangle)]
pub extern "C" fn answer_len() -> usize {
    ANSWER.with(|a| a.borrow().len())
}
