//! The pool natively: `n` threads (rayon's pool's size by default), each
//! like one of the page's Web Workers: it runs its jobs in the order they
//! come and keeps its ensemble shards between them (`cells::Worker`).

use std::sync::mpsc::{Receiver, Sender, channel};

use super::{Answer, Pool};
use crate::sim::explore::cells::Worker;

pub struct Threads {
    jobs: Vec<Sender<(u64, String)>>,
    rx: Receiver<(u64, Answer)>,
    /// A thread ended (it panicked): the pool is given up.
    stopped: bool,
}

impl Threads {
    pub fn new(n: usize) -> Result<Self, String> {
        let (tx, rx) = channel();
        let mut jobs = Vec::new();
        for k in 0..n.max(1) {
            let (job_tx, job_rx) = channel::<(u64, String)>();
            let tx = tx.clone();
            std::thread::Builder::new()
                .name(format!("sleigh-worker-{k}"))
                .spawn(move || {
                    let mut worker = Worker::default();
                    // Ends when the pool is dropped (its senders with it).
                    for (id, job) in job_rx {
                        if tx.send((id, worker.run(&job))).is_err() {
                            break;
                        }
                    }
                })
                .map_err(|e| format!("starting a worker thread: {e}"))?;
            jobs.push(job_tx);
        }
        Ok(Self { jobs, rx, stopped: false })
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

    fn poll(&mut self) -> Vec<(u64, Answer)> {
        let mut answers: Vec<_> = self.rx.try_iter().collect();
        if std::mem::take(&mut self.stopped) {
            answers.push((u64::MAX, Err("a worker thread stopped".to_string())));
        }
        answers
    }
}
