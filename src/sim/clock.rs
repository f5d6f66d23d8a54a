//! A stopwatch for the timings the core reports (the panel method's, a re-plan's).
//! The bare wasm32 core has no clock: it reports NaN.

/// Starts a stopwatch; calling the result gives the milliseconds since.
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
pub fn stopwatch() -> impl FnOnce() -> f64 {
    let start = web_time::Instant::now();
    move || start.elapsed().as_secs_f64() * 1e3
}

#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
pub fn stopwatch() -> impl FnOnce() -> f64 {
    || f64::NAN
}
