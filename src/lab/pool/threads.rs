//! The pool natively: `n` threads (rayon's pool's size by default), each
//! like one of the page's Web Workers: it runs its jobs in the order they
//! come and keeps its ensemble shards between them (`cells::Worker`).

use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};

use super::{Answer, Pool, PoolStats};
use crate::sim::explore::cells::Worker;

pub struct Threads {
    jobs: Vec<Sender<(u64, String)>>,
    rx: Receiver<(u64, Answer)>,
    /// A thread ended (it panicked): the pool is given up.
    stopped: bool,
    /// Jobs taken back: a thread skips them when it comes to them.
    pub(super) withdrawn: Arc<Mutex<HashSet<u64>>>,
    /// How many the threads have skipped.
    skipped: Arc<AtomicUsize>,
}

impl Threads {
    pub fn new(n: usize) -> Result<Self, String> {
        let (tx, rx) = channel();
        let withdrawn: Arc<Mutex<HashSet<u64>>> = Arc::default();
        let skipped: Arc<AtomicUsize> = Arc::default();
        let mut jobs = Vec::new();
        for k in 0..n.max(1) {
            let (job_tx, job_rx) = channel::<(u64, String)>();
            let (tx, withdrawn, skipped) = (tx.clone(), withdrawn.clone(), skipped.clone());
            std::thread::Builder::new()
                .name(format!("sleigh-worker-{k}"))
                .spawn(move || {
                    let mut worker = Worker::default();
                    // Ends when the pool is dropped (its senders with it).
                    for (id, job) in job_rx {
                        if withdrawn.lock().is_ok_and(|mut w| w.remove(&id)) {
                            skipped.fetch_add(1, Ordering::Relaxed);
                            continue;
                        }
                        if tx.send((id, worker.run(&job))).is_err() {
                            break;
                        }
                    }
                })
                .map_err(|e| format!("starting a worker thread: {e}"))?;
            jobs.push(job_tx);
        }
        Ok(Self { jobs, rx, stopped: false, withdrawn, skipped })
    }
}

impl Pool for Threads {
    fn workers(&self) -> usize {
        self.jobs.len()
    }

    fn submit_to(&mut self, worker: usize, id: u64, job: String) {
        if let Some(tx) = self.jobs.get(worker % self.jobs.len().max(1)) {
            self.stopped |= tx.send((id, job)).is_err();
        }
    }

    fn stats(&self) -> PoolStats {
        PoolStats { withdrawn: self.skipped.load(Ordering::Relaxed), ..PoolStats::default() }
    }

    fn withdraw(&mut self, ids: &[u64]) {
        if let Ok(mut w) = self.withdrawn.lock() {
            w.extend(ids);
        }
    }

    fn poll(&mut self) -> Vec<(u64, Answer)> {
        let mut answers: Vec<_> = self.rx.try_iter().collect();
        // A job that answered ran: it is no longer to skip.
        if let Ok(mut w) = self.withdrawn.lock()
            && !w.is_empty()
        {
            for (id, _) in &answers {
                w.remove(id);
            }
        }
        if std::mem::take(&mut self.stopped) {
            answers.push((u64::MAX, Err("a worker thread stopped".to_string())));
        }
        answers
    }
}
