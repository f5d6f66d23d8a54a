//! Work off the frame: a pool of workers (the page's Web Workers, threads
//! natively) computes batches of a map's cells and an orbit diagram's columns
//! as text jobs ([`CellJob`], [`ColumnJob`]), and advances a large ensemble's
//! members, which each worker keeps ([`ShardJob`]). The lab hands maps out in
//! the coarse-to-fine order and places the answers as they come, so the frame
//! only draws. Where there is no pool (`workers=0`), before a worker is ready,
//! or once one fails, the frame computes them.
//!
//! [`ShardJob`]: crate::sim::explore::shard::ShardJob

use std::collections::HashMap;

use super::Lab;
use crate::lab::ensemble::{Ensemble, Post};
use crate::sim::explore::cells::{CellJob, ColumnJob, Job, read_column, read_text};
use crate::sim::explore::map::{Batch, Map};
use crate::sim::explore::orbit::Orbit;

/// Cells a job holds, by level: few on the coarser levels, so they spread
/// over every worker at once; more on the finest, so a worker holds work for
/// longer than the page's slowest frames, which hand it out. (The coarse
/// level's 16 is for tests and pools that take it.)
pub const BATCH: [usize; 3] = [16, 32, 64];
/// Jobs each worker holds at once: one running and the rest waiting, so it
/// does not idle between the page's frames, which hand out work (SwiftShader's
/// frames take 300 ms and more; a job of 64 cells at T = 200 about 70 ms).
pub const IN_FLIGHT: usize = 16;
/// And a map's cells each worker holds at once. In the page: 24 jobs of the
/// 32×32 level, 12 of the 64×64, about 0.7 s of a worker's time, which a new
/// map's jobs wait behind there (the frame computes a new map's coarse level
/// itself, so its first picture does not wait). Half as many left the faster
/// core (libm's sine, wasm SIMD) waiting for SwiftShader's frames a third of
/// the time: the page's map took 8.1-8.4 s, against 7.7 s with these.
/// Natively frames come every few milliseconds and jobs are taken back
/// ([`Pool::withdraw`]), so half as many keep the threads busy.
#[cfg(target_arch = "wasm32")]
pub const CELLS_IN_FLIGHT: usize = 768;
#[cfg(not(target_arch = "wasm32"))]
pub const CELLS_IN_FLIGHT: usize = 384;

/// A job's answer: its bytes (a map's or an orbit's text, a shard's rows), or
/// why its worker failed.
pub type Answer = Result<Vec<u8>, String>;

/// Workers that run jobs and answer later, each its own jobs in the order
/// they were given (a shard's members see their edits in order).
pub trait Pool {
    /// How many run at once.
    fn workers(&self) -> usize;
    /// How many have loaded and take jobs: until one has, the frame computes
    /// the map, so a map opened with the page does not wait for them.
    fn ready(&self) -> usize {
        self.workers()
    }
    /// Gives a job to worker `worker` (of [`Pool::workers`]); its answer
    /// comes back from [`Pool::poll`] under `id`.
    fn submit_to(&mut self, worker: usize, id: u64, job: String);
    /// The answers so far, by job id.
    fn poll(&mut self) -> Vec<(u64, Answer)>;
    /// Takes back the jobs `ids` that have not started: they never answer.
    /// (A map's or an orbit's only: a shard's jobs all run, in order.) The
    /// page's workers cannot: a Web Worker sees a message only once it has
    /// run the jobs before it, so their answers are dropped as they come.
    fn withdraw(&mut self, _ids: &[u64]) {}
    /// What the workers said of themselves (zeros where they say nothing).
    fn stats(&self) -> PoolStats {
        PoolStats::default()
    }
}

/// What a pool's workers say of themselves, all together.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoolStats {
    /// Their memory in bytes, as they last said (the soak test).
    pub memory: usize,
    /// Milliseconds spent inside jobs: with the wall time, whether they wait
    /// for work or share their cores.
    pub busy_ms: f64,
    /// Jobs taken back before they started ([`Pool::withdraw`], natively).
    pub withdrawn: usize,
}

/// What a job in flight holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Held {
    Cells(Batch),
    Column(usize),
    /// A round of a shard's rows: the shard and the round.
    Rows(u64, u64),
    /// A shard's job answered with nothing to place.
    Quiet,
}

/// A round's rows, as they came: the shard, the round, the bytes.
pub type Rows = (u64, u64, Vec<u8>);

/// The lab's side of a pool: the jobs in flight and what they hold.
pub struct Work {
    pool: Box<dyn Pool>,
    next_id: u64,
    /// The worker the next map or orbit job goes to.
    next_worker: usize,
    in_flight: HashMap<u64, Held>,
}

impl Work {
    pub fn new(pool: Box<dyn Pool>) -> Self {
        Self { pool, next_id: 0, next_worker: 0, in_flight: HashMap::new() }
    }

    pub fn workers(&self) -> usize {
        self.pool.workers()
    }

    /// Whether a worker has loaded.
    pub fn ready(&self) -> bool {
        self.pool.ready() > 0
    }

    /// A new map: the old one's jobs are taken back, and the answers of those
    /// already started dropped when they come.
    pub fn forget(&mut self) {
        self.forget_where(|h| matches!(h, Held::Cells(_)));
    }

    /// A new orbit diagram: the same for the old one's columns.
    pub fn forget_orbit(&mut self) {
        self.forget_where(|h| matches!(h, Held::Column(_)));
    }

    fn forget_where(&mut self, old: impl Fn(&Held) -> bool) {
        let ids: Vec<u64> = self.in_flight.iter().filter(|(_, h)| old(h)).map(|(&id, _)| id).collect();
        self.in_flight.retain(|_, h| !old(h));
        if !ids.is_empty() {
            self.pool.withdraw(&ids);
        }
    }

    /// A map's cells the workers hold.
    fn cells_in_flight(&self) -> usize {
        self.in_flight.values().map(|h| if let Held::Cells(b) = h { b.end - b.start } else { 0 }).sum()
    }

    fn submit(&mut self, worker: usize, held: Held, job: &Job) -> Result<(), String> {
        let job = serde_json::to_string(job).map_err(|e| e.to_string())?;
        self.next_id += 1;
        self.in_flight.insert(self.next_id, held);
        self.pool.submit_to(worker, self.next_id, job);
        Ok(())
    }

    /// Posts an ensemble's jobs, in order.
    pub fn post(&mut self, posts: Vec<Post>) -> Result<(), String> {
        for Post { worker, job, rows } in posts {
            let held = rows.map_or(Held::Quiet, |(shard, round)| Held::Rows(shard, round));
            self.submit(worker, held, &Job::Shard(job))?;
        }
        Ok(())
    }

    /// Places the answers in and hands out work, the map's cells first, then
    /// the orbit diagram's columns, until every worker holds [`IN_FLIGHT`]
    /// jobs or [`CELLS_IN_FLIGHT`] cells; whether the pool has them (not
    /// before a worker is ready), and the shards' rows that came. A worker's
    /// failure is returned: the caller falls back to the frame (what it held
    /// is handed out again there).
    pub fn pump(
        &mut self,
        mut map: Option<&mut Map>,
        mut orbit: Option<&mut Orbit>,
    ) -> Result<(bool, Vec<Rows>), String> {
        let mut rows = Vec::new();
        for (id, answer) in self.pool.poll() {
            // A worker that failed fails the pool, whichever job it held.
            let answer = answer?;
            let text = || std::str::from_utf8(&answer).map_err(|e| format!("a worker's answer: {e}"));
            match self.in_flight.remove(&id) {
                Some(Held::Cells(b)) => {
                    if let Some(m) = map.as_deref_mut() {
                        m.accept(b, read_text(text()?)?.into_results(b.start));
                    }
                }
                Some(Held::Column(c)) => {
                    if let Some(o) = orbit.as_deref_mut() {
                        o.accept_column(c, read_column(text()?)?);
                    }
                }
                Some(Held::Rows(shard, round)) => rows.push((shard, round, answer)),
                Some(Held::Quiet) | None => {}
            }
        }
        if !self.ready() {
            return Ok((false, rows));
        }
        let workers = self.pool.workers().max(1);
        let held = |h: &&Held| matches!(h, Held::Cells(_) | Held::Column(_));
        while self.in_flight.values().filter(held).count() < IN_FLIGHT * workers
            && self.cells_in_flight() < CELLS_IN_FLIGHT * workers
        {
            let (held, job) = match (map.as_deref_mut(), orbit.as_deref_mut()) {
                (Some(m), _) if m.busy() => {
                    // From the 32×32 level: the frame computes the coarse one.
                    let size = BATCH[m.handing_level().clamp(1, BATCH.len() - 1)];
                    let Some(b) = m.next_batch_from(1, size) else { break };
                    (Held::Cells(b), Job::Map(CellJob::of(m, b)))
                }
                (_, Some(o)) => {
                    let Some(c) = o.next_column() else { break };
                    (Held::Column(c), Job::Orbit(ColumnJob::of(o, c)))
                }
                _ => break,
            };
            let worker = self.next_worker % workers;
            self.next_worker += 1;
            self.submit(worker, held, &job)?;
        }
        Ok((true, rows))
    }
}

impl Lab {
    /// Hands maps, orbit diagrams and large ensembles to `pool` from now on
    /// (None: the frame computes them); a map under way goes on from its first
    /// cell not in.
    pub fn set_pool(&mut self, pool: Option<Box<dyn Pool>>) {
        self.work = pool.map(Work::new);
        // Shards in the old pool's workers are gone: the members come back,
        // and go to the new pool's once one of its workers has loaded.
        let t = self.t();
        if let Some(ens) = &mut self.ensemble {
            ens.come_back(t);
        }
        if let Some(m) = &mut self.map {
            m.rewind();
        }
    }

    /// How many workers compute maps (0: the frame does).
    pub fn map_workers(&self) -> usize {
        self.work.as_ref().map_or(0, Work::workers)
    }

    /// How many workers have loaded (the map test's timeline).
    pub fn workers_ready(&self) -> usize {
        self.work.as_ref().map_or(0, |w| w.pool.ready())
    }

    /// Workers a new ensemble from [`crate::lab::ensemble::AWAY_FROM`]
    /// members goes to: none until one has loaded.
    pub(super) fn ensemble_workers(&self) -> usize {
        self.work.as_ref().filter(|w| w.ready()).map_or(0, Work::workers)
    }

    /// The ensemble from now on; the old one's shards are dropped in the workers.
    pub(super) fn replace_ensemble(&mut self, new: Option<Ensemble>) {
        let old = std::mem::replace(&mut self.ensemble, new);
        if let (Some(old), Some(w)) = (old, &mut self.work)
            && let Err(why) = w.post(old.retire())
        {
            self.pool_failure = Some(format!("workers: {why}"));
        }
    }

    /// What the workers say of themselves (zeros without workers).
    pub fn pool_stats(&self) -> PoolStats {
        self.work.as_ref().map_or(PoolStats::default(), |w| w.pool.stats())
    }

    /// Why the workers were given up, once (the app shows it as a notice).
    pub fn take_pool_failure(&mut self) -> Option<String> {
        self.pool_failure.take()
    }

    /// The map's cells per second since it opened.
    pub fn map_rate(&self) -> Option<f64> {
        let (map, opened) = (self.map.as_ref()?, self.map_clock?);
        let secs = opened.elapsed().as_secs_f64();
        (secs > 0.0).then(|| map.cells().0 as f64 / secs)
    }

    /// Whether a map or an orbit diagram waits on the pool's answers (the
    /// frame has nothing to compute for them: the app repaints only to pick
    /// them up).
    pub fn waiting_on_pool(&self) -> bool {
        self.work.as_ref().is_some_and(|w| w.pool.ready() > 0)
            // The frame computes a map's coarse level itself.
            && (self.map.as_ref().is_some_and(|m| m.busy() && m.handing_level() > 0)
                || self.orbit.as_ref().is_some_and(|o| !o.complete())
                || self.ensemble.as_ref().is_some_and(Ensemble::waiting))
    }

    /// Stops computing the map: the finest level done stays.
    pub fn cancel_map(&mut self) {
        if let Some(m) = &mut self.map {
            m.stop();
        }
        if let Some(w) = &mut self.work {
            w.forget();
        }
    }

    /// The frame's part of the pool: the ensemble's jobs and maps' and
    /// orbit diagrams' out, answers in. Whether the pool has the map or the
    /// diagram; a worker's failure (a load that failed too, with nothing to
    /// compute yet) gives the pool up, with a notice, and the frame computes
    /// the rest, the ensemble's members made again in it.
    pub(super) fn pump_pool(&mut self) -> bool {
        let why = match self.pump_work() {
            Ok(taken) => return taken,
            Err(why) => why,
        };
        if let Some(m) = &mut self.map {
            m.rewind();
        }
        if let Some(o) = &mut self.orbit {
            o.rewind();
        }
        self.work = None;
        let t = self.t();
        let mut what = "maps and orbit diagrams go on in the frame";
        if let Some(ens) = self.ensemble.as_mut().filter(|e| e.away().is_some()) {
            ens.come_back(t);
            what = "maps, orbit diagrams and the ensemble go on in the frame";
        }
        self.pool_failure = Some(format!("workers: {why}; {what}"));
        false
    }

    fn pump_work(&mut self) -> Result<bool, String> {
        let Some(work) = self.work.as_mut() else { return Ok(false) };
        let t = self.main.sim().t();
        if let Some(ens) = &mut self.ensemble {
            if work.ready() {
                ens.go_away(work.workers(), t);
            }
            ens.ask(t);
            work.post(ens.take_posts())?;
        }
        let map = self.map.as_mut().filter(|m| m.busy());
        let orbit = self.orbit.as_mut().filter(|o| !o.complete());
        let (taken, rows) = work.pump(map, orbit)?;
        if let Some(ens) = &mut self.ensemble {
            let (origin, min_distance) = {
                let trail = self.main.trail();
                (trail.origin, trail.min_distance)
            };
            for (shard, round, bytes) in rows {
                if ens.holds(shard) {
                    ens.accept(shard, round, &bytes, origin, min_distance)?;
                }
            }
        }
        Ok(taken)
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod threads;
#[cfg(not(target_arch = "wasm32"))]
pub use threads::Threads;

#[cfg(test)]
mod tests;
