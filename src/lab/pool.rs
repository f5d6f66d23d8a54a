//! Maps and orbit diagrams off the frame: a pool of workers (the page's Web
//! Workers, rayon's threads natively) computes batches of a map's cells and an
//! orbit diagram's columns as text jobs ([`CellJob`], [`ColumnJob`]); the lab
//! hands them out in the coarse-to-fine order and places the answers as they
//! come, so the frame only draws. Where there is no pool (`workers=0`), before
//! a worker is ready, or once one fails, the frame computes them.

use std::collections::HashMap;

use super::Lab;
use crate::sim::explore::cells::{CellJob, ColumnJob, Job, read_column, read_text};
use crate::sim::explore::map::{Batch, Map};
use crate::sim::explore::orbit::Orbit;

/// Cells a job holds, by level: few on the coarse level, so it spreads over
/// every worker at once; more on the finer ones, so a worker holds work for
/// longer than the page's slowest frames, which hand it out.
pub const BATCH: [usize; 3] = [16, 32, 64];
/// Jobs each worker holds at once: one running and the rest waiting, so it
/// does not idle between the page's frames, which hand out work (SwiftShader's
/// frames take 100 ms and more; a job of 16 cells at T = 200 about as long).
pub const IN_FLIGHT: usize = 6;

/// Workers that run jobs and answer later.
pub trait Pool {
    /// How many run at once.
    fn workers(&self) -> usize;
    /// How many have loaded and take jobs: until one has, the frame computes
    /// the map, so a map opened with the page does not wait for them.
    fn ready(&self) -> usize {
        self.workers()
    }
    /// Starts a job; its answer comes back from [`Pool::poll`] under `id`.
    fn submit(&mut self, id: u64, job: String);
    /// The answers so far: each job's id and its text, or why its worker failed.
    fn poll(&mut self) -> Vec<(u64, Result<String, String>)>;
}

/// What a job in flight holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Held {
    Cells(Batch),
    Column(usize),
}

/// The lab's side of a pool: the jobs in flight and what they hold.
pub struct MapWork {
    pool: Box<dyn Pool>,
    next_id: u64,
    in_flight: HashMap<u64, Held>,
}

impl MapWork {
    pub fn new(pool: Box<dyn Pool>) -> Self {
        Self { pool, next_id: 0, in_flight: HashMap::new() }
    }

    pub fn workers(&self) -> usize {
        self.pool.workers()
    }

    /// A new map: the answers of jobs for the old one are dropped when they come.
    pub fn forget(&mut self) {
        self.in_flight.retain(|_, h| !matches!(h, Held::Cells(_)));
    }

    /// A new orbit diagram: the same for the old one's columns.
    pub fn forget_orbit(&mut self) {
        self.in_flight.retain(|_, h| !matches!(h, Held::Column(_)));
    }

    /// Places the answers in and hands out work, the map's cells first, then
    /// the orbit diagram's columns, until every worker holds [`IN_FLIGHT`]
    /// jobs; whether the pool has them (not before a worker is ready). A
    /// worker's failure is returned: the caller falls back to the frame (what
    /// it held is handed out again there).
    pub fn pump(&mut self, mut map: Option<&mut Map>, mut orbit: Option<&mut Orbit>) -> Result<bool, String> {
        for (id, answer) in self.pool.poll() {
            // A worker that failed fails the pool, whichever job it held.
            let answer = answer?;
            match self.in_flight.remove(&id) {
                Some(Held::Cells(b)) => {
                    if let Some(m) = map.as_deref_mut() {
                        m.accept(b, read_text(&answer)?.into_results(b.start));
                    }
                }
                Some(Held::Column(c)) => {
                    if let Some(o) = orbit.as_deref_mut() {
                        o.accept_column(c, read_column(&answer)?);
                    }
                }
                None => {}
            }
        }
        if self.pool.ready() == 0 {
            return Ok(false);
        }
        while self.in_flight.len() < IN_FLIGHT * self.pool.workers().max(1) {
            let (held, job) = match (map.as_deref_mut(), orbit.as_deref_mut()) {
                (Some(m), _) if m.busy() => {
                    let Some(b) = m.next_batch(BATCH[m.handing_level().min(BATCH.len() - 1)]) else { break };
                    (Held::Cells(b), Job::Map(CellJob::of(m, b)))
                }
                (_, Some(o)) => {
                    let Some(c) = o.next_column() else { break };
                    (Held::Column(c), Job::Orbit(ColumnJob::of(o, c)))
                }
                _ => break,
            };
            let job = serde_json::to_string(&job).map_err(|e| e.to_string())?;
            self.next_id += 1;
            self.in_flight.insert(self.next_id, held);
            self.pool.submit(self.next_id, job);
        }
        Ok(true)
    }
}

impl Lab {
    /// Hands maps to `pool` from now on (None: the frame computes them); a
    /// map under way goes on from its first cell not in.
    pub fn set_pool(&mut self, pool: Option<Box<dyn Pool>>) {
        self.map_work = pool.map(MapWork::new);
        if let Some(m) = &mut self.map {
            m.rewind();
        }
    }

    /// How many workers compute maps (0: the frame does).
    pub fn map_workers(&self) -> usize {
        self.map_work.as_ref().map_or(0, MapWork::workers)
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
        self.map_work.as_ref().is_some_and(|w| w.pool.ready() > 0)
            && (self.map.as_ref().is_some_and(|m| m.busy()) || self.orbit.as_ref().is_some_and(|o| !o.complete()))
    }

    /// Stops computing the map: the finest level done stays.
    pub fn cancel_map(&mut self) {
        if let Some(m) = &mut self.map {
            m.stop();
        }
        if let Some(w) = &mut self.map_work {
            w.forget();
        }
    }

    /// The frame's part of pooled maps and orbit diagrams: answers in, work
    /// out. Whether the pool has them; a worker's failure (a load that failed
    /// too, with nothing to compute yet) gives the pool up, with a notice, and
    /// the frame computes the rest.
    pub(super) fn pump_pool(&mut self) -> bool {
        let Some(work) = self.map_work.as_mut() else { return false };
        let map = self.map.as_mut().filter(|m| m.busy());
        let orbit = self.orbit.as_mut().filter(|o| !o.complete());
        let why = match work.pump(map, orbit) {
            Ok(taken) => return taken,
            Err(why) => why,
        };
        if let Some(m) = &mut self.map {
            m.rewind();
        }
        if let Some(o) = &mut self.orbit {
            o.rewind();
        }
        self.map_work = None;
        self.pool_failure = Some(format!("workers: {why}; maps and orbit diagrams go on in the frame"));
        false
    }
}

/// rayon's threads, natively: `n` of them, each job on one.
#[cfg(not(target_arch = "wasm32"))]
pub struct Threads {
    pool: rayon::ThreadPool,
    n: usize,
    tx: std::sync::mpsc::Sender<(u64, Result<String, String>)>,
    rx: std::sync::mpsc::Receiver<(u64, Result<String, String>)>,
}

#[cfg(not(target_arch = "wasm32"))]
impl Threads {
    pub fn new(n: usize) -> Result<Self, String> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build().map_err(|e| e.to_string())?;
        let (tx, rx) = std::sync::mpsc::channel();
        Ok(Self { pool, n: n.max(1), tx, rx })
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Pool for Threads {
    fn workers(&self) -> usize {
        self.n
    }

    fn submit(&mut self, id: u64, job: String) {
        let tx = self.tx.clone();
        self.pool.spawn(move || {
            let _ = tx.send((id, Ok(crate::sim::explore::cells::run_text(&job))));
        });
    }

    fn poll(&mut self) -> Vec<(u64, Result<String, String>)> {
        self.rx.try_iter().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Tolerance;
    use crate::sim::explore::map::MapSpec;
    use crate::sim::scenario::presets;

    /// A pool that answers every job at the next poll, last first.
    struct Backwards(Vec<(u64, String)>, bool);

    impl Pool for Backwards {
        fn workers(&self) -> usize {
            3
        }
        fn submit(&mut self, id: u64, job: String) {
            self.0.push((id, job));
        }
        fn poll(&mut self) -> Vec<(u64, Result<String, String>)> {
            let jobs = std::mem::take(&mut self.0);
            let fail = !jobs.is_empty() && std::mem::take(&mut self.1);
            jobs.into_iter()
                .rev()
                .map(|(id, job)| {
                    if fail {
                        (id, Err("it fell over".into()))
                    } else {
                        (id, Ok(crate::sim::explore::cells::run_text(&job)))
                    }
                })
                .collect()
        }
    }

    fn frame_map(spec: MapSpec) -> Map {
        let mut m = Map::new(presets::find("fig-3.4.15").unwrap().scenario, spec, Tolerance::default());
        while !m.complete() {
            m.step(&mut || false);
        }
        m
    }

    /// Jobs in flight stay within the workers' share, answers out of order
    /// fill the map the frame would (the same digest), natively on threads too.
    #[test]
    fn a_pool_fills_the_frames_map() {
        let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
        let want = frame_map(spec).digest();
        let base = presets::find("fig-3.4.15").unwrap().scenario;
        let mut map = Map::new(base.clone(), spec, Tolerance::default());
        let mut work = MapWork::new(Box::new(Backwards(Vec::new(), false)));
        while !map.complete() {
            work.pump(Some(&mut map), None).unwrap();
            assert!(work.in_flight.len() <= IN_FLIGHT * 3);
        }
        assert_eq!(map.digest(), want);
        let mut map = Map::new(base, spec, Tolerance::default());
        let mut work = MapWork::new(Box::new(Threads::new(2).unwrap()));
        while !map.complete() {
            work.pump(Some(&mut map), None).unwrap();
            std::thread::yield_now();
        }
        assert_eq!(map.digest(), want);
    }

    /// A worker's failure is told, and the map, rewound, finishes in the frame.
    #[test]
    fn a_failed_worker_leaves_the_map_to_the_frame() {
        let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
        let mut map = Map::new(presets::find("fig-3.4.15").unwrap().scenario, spec, Tolerance::default());
        let mut work = MapWork::new(Box::new(Backwards(Vec::new(), true)));
        work.pump(Some(&mut map), None).unwrap();
        assert_eq!(work.pump(Some(&mut map), None).unwrap_err(), "it fell over");
        map.rewind();
        while !map.complete() {
            map.step(&mut || false);
        }
        assert_eq!(map.digest(), frame_map(spec).digest());
    }

    /// In the lab: a pooled map is the frame's map bit for bit, and a pool
    /// that fails is given up with a notice naming the workers, the frame
    /// finishing the map.
    #[test]
    fn the_lab_hands_maps_to_its_pool_and_falls_back_to_the_frame() {
        let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
        let want = frame_map(spec).digest();
        for (pool, fails) in [
            (Box::new(Threads::new(2).unwrap()) as Box<dyn Pool>, false),
            (Box::new(Backwards(Vec::new(), true)), true),
        ] {
            let mut lab = Lab::from_preset("fig-3.4.15");
            lab.set_pool(Some(pool));
            lab.open_map(spec).unwrap();
            // Waits on the map, not on a count of frames: the threads take
            // what the machine gives them (a minute at most).
            for _ in 0..60_000 {
                if lab.map().unwrap().complete() {
                    break;
                }
                lab.frame(0.0, web_time::Duration::from_millis(5));
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            assert_eq!(lab.map().unwrap().digest(), want);
            let failure = lab.take_pool_failure();
            assert_eq!(failure.is_some(), fails, "{failure:?}");
            assert_eq!(lab.map_workers(), if fails { 0 } else { 2 });
            if let Some(f) = failure {
                assert!(f.starts_with("workers: it fell over"), "{f}");
            }
        }
    }

    /// Until a worker is ready the pool takes nothing: the frame computes.
    #[test]
    fn a_pool_not_yet_loaded_leaves_the_map_to_the_frame() {
        struct Loading;
        impl Pool for Loading {
            fn workers(&self) -> usize {
                2
            }
            fn ready(&self) -> usize {
                0
            }
            fn submit(&mut self, _: u64, _: String) {
                panic!("no job before a worker is ready");
            }
            fn poll(&mut self) -> Vec<(u64, Result<String, String>)> {
                Vec::new()
            }
        }
        let mut lab = Lab::from_preset("fig-3.4.15");
        lab.set_pool(Some(Box::new(Loading)));
        lab.open_map(MapSpec { t_end: 2.0, ..MapSpec::default() }).unwrap();
        assert!(!lab.waiting_on_pool() && lab.background_work(), "the frame has the map");
        lab.frame(0.0, web_time::Duration::from_millis(5));
        assert!(lab.map().unwrap().cells().0 > 0, "the frame computed cells");
    }

    /// An orbit diagram on the pool: its columns, answered backwards, are
    /// the frame's (the same points, column by column).
    #[test]
    fn a_pool_fills_the_frames_orbit_diagram() {
        use crate::sim::explore::orbit::{COLUMNS, OrbitSpec};
        let spec = OrbitSpec { transient: 10.0, count: 3, t_end: 30.0, ..OrbitSpec::default() };
        let base = presets::find("fig-3.4.7").unwrap().scenario;
        let mut frame = Orbit::new(base.clone(), spec, Tolerance::default());
        while !frame.complete() {
            frame.step(&mut || false);
        }
        let mut pooled = Orbit::new(base, spec, Tolerance::default());
        let mut work = MapWork::new(Box::new(Backwards(Vec::new(), false)));
        while !pooled.complete() {
            work.pump(None, Some(&mut pooled)).unwrap();
        }
        let sorted = |o: &Orbit| {
            let mut p: Vec<[u64; 2]> = o.points.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
            p.sort();
            p
        };
        assert!(frame.points.len() >= COLUMNS, "{} points", frame.points.len());
        assert_eq!(sorted(&pooled), sorted(&frame));
    }
}
