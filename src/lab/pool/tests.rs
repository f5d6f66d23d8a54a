use std::cell::RefCell;
use std::rc::Rc;

use super::*;
use crate::sim::Tolerance;
use crate::sim::explore::cells::Worker;
use crate::sim::explore::map::MapSpec;
use crate::sim::scenario::presets;

/// A pool of three workers that runs every job at the next poll, each
/// worker's in order, and answers them last first; failing once if asked.
struct Backwards {
    jobs: Vec<(usize, u64, String)>,
    /// Shared with the test, which looks at the shards they keep.
    workers: Rc<RefCell<[Worker; 3]>>,
    fail: bool,
    /// The jobs taken back, shared with the test.
    withdrawn: Rc<RefCell<Vec<u64>>>,
}

impl Backwards {
    fn new(fail: bool) -> Self {
        Self { jobs: Vec::new(), workers: Default::default(), fail, withdrawn: Default::default() }
    }
}

impl Pool for Backwards {
    fn workers(&self) -> usize {
        3
    }
    fn submit_to(&mut self, worker: usize, id: u64, job: String) {
        self.jobs.push((worker, id, job));
    }
    fn withdraw(&mut self, ids: &[u64]) {
        self.jobs.retain(|(_, id, _)| !ids.contains(id));
        self.withdrawn.borrow_mut().extend(ids);
    }
    fn poll(&mut self) -> Vec<(u64, Answer)> {
        let jobs = std::mem::take(&mut self.jobs);
        let fail = !jobs.is_empty() && std::mem::take(&mut self.fail);
        let mut answers: Vec<(u64, Answer)> = jobs
            .into_iter()
            .map(
                |(w, id, job)| {
                    if fail { (id, Err("it fell over".into())) } else { (id, self.workers.borrow_mut()[w].run(&job)) }
                },
            )
            .collect();
        answers.reverse();
        answers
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
/// fill the map the frame would (the same digest), natively on threads too;
/// the pool takes the finer levels, the frame the coarse one.
#[test]
fn a_pool_fills_the_frames_map() {
    let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
    let want = frame_map(spec).digest();
    let base = presets::find("fig-3.4.15").unwrap().scenario;
    let mut map = Map::new(base.clone(), spec, Tolerance::default());
    let mut work = Work::new(Box::new(Backwards::new(false)));
    while !map.complete() {
        work.pump(Some(&mut map), None).unwrap();
        assert!(work.in_flight.values().all(|h| !matches!(h, Held::Cells(b) if b.level == 0)), "not the coarse level");
        map.step_up_to(1, &mut || false);
        assert!(work.in_flight.len() <= IN_FLIGHT * 3);
        let cells = work.cells_in_flight();
        assert!(cells <= CELLS_IN_FLIGHT * 3 + BATCH[2], "{cells} cells held");
    }
    assert_eq!(map.digest(), want);
    let mut map = Map::new(base, spec, Tolerance::default());
    let mut work = Work::new(Box::new(Threads::new(2).unwrap()));
    while !map.complete() {
        work.pump(Some(&mut map), None).unwrap();
        map.step_up_to(1, &mut || false);
        std::thread::yield_now();
    }
    assert_eq!(map.digest(), want);
}

/// A new map takes the old one's jobs back, every one not answered, and
/// fills in as the frame's would; a thread skips a job taken back.
#[test]
fn a_new_map_takes_the_old_ones_jobs_back() {
    let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
    let base = presets::find("fig-3.4.15").unwrap().scenario;
    let pool = Backwards::new(false);
    let withdrawn = pool.withdrawn.clone();
    let mut work = Work::new(Box::new(pool));
    let mut old = Map::new(base.clone(), spec, Tolerance::default());
    old.step_up_to(1, &mut || false);
    work.pump(Some(&mut old), None).unwrap();
    let mut held: Vec<u64> = work.in_flight.keys().copied().collect();
    assert!(!held.is_empty(), "the old map's jobs are out");
    work.forget();
    held.sort();
    withdrawn.borrow_mut().sort();
    assert_eq!(*withdrawn.borrow(), held, "every job of the old map is taken back");
    let other = MapSpec { t_end: 3.0, ..spec };
    let mut new = Map::new(base, other, Tolerance::default());
    while !new.complete() {
        work.pump(Some(&mut new), None).unwrap();
        new.step_up_to(1, &mut || false);
    }
    assert_eq!(new.digest(), frame_map(other).digest());

    // Natively: a job taken back before its thread comes to it never answers
    // (taken back before it is given, so the thread cannot have started it).
    let mut threads = Threads::new(1).unwrap();
    let m = frame_map(spec);
    let b = Batch { level: 1, start: 0, end: 4 };
    let job = serde_json::to_string(&Job::Map(CellJob::of(&m, b))).unwrap();
    threads.withdraw(&[1]);
    threads.submit_to(0, 1, job.clone());
    threads.submit_to(0, 2, job);
    let mut answers = Vec::new();
    while !answers.iter().any(|(id, _)| *id == 2) {
        answers.extend(threads.poll());
        std::thread::yield_now();
    }
    assert_eq!(answers.iter().map(|(id, _)| *id).collect::<Vec<_>>(), [2], "the job taken back did not run");
    assert!(threads.withdrawn.lock().unwrap().is_empty(), "nothing is left to skip");
    assert_eq!(threads.stats().withdrawn, 1, "the thread says it skipped one");
}

/// A worker's failure is told, and the map, rewound, finishes in the frame.
#[test]
fn a_failed_worker_leaves_the_map_to_the_frame() {
    let spec = MapSpec { t_end: 2.0, ..MapSpec::default() };
    let mut map = Map::new(presets::find("fig-3.4.15").unwrap().scenario, spec, Tolerance::default());
    let mut work = Work::new(Box::new(Backwards::new(true)));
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
    for (pool, fails) in
        [(Box::new(Threads::new(2).unwrap()) as Box<dyn Pool>, false), (Box::new(Backwards::new(true)), true)]
    {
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
        fn submit_to(&mut self, _: usize, _: u64, _: String) {
            panic!("no job before a worker is ready");
        }
        fn poll(&mut self) -> Vec<(u64, Answer)> {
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
    let mut work = Work::new(Box::new(Backwards::new(false)));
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

fn big_ensemble() -> crate::sim::explore::ensemble::EnsembleSpec {
    use crate::sim::explore::ensemble::EnsembleSpec;
    EnsembleSpec { n: crate::lab::ensemble::AWAY_FROM, spread: EnsembleSpec::spread_from_link("p1:0.1").unwrap() }
}

/// Frames of 0.05 s, with a live edit after the third.
fn run_frames(lab: &mut Lab) {
    for k in 0..6 {
        if k == 3 {
            lab.set_params(crate::sim::Params { A: 2.5, ..lab.scenario().params }).unwrap();
        }
        lab.frame(0.05, web_time::Duration::from_secs(5));
    }
}

/// An ensemble from `AWAY_FROM` members runs in the workers and is the
/// frame's: with a live edit on the way, every member's row equals the
/// frame's ensemble's at the same time, bit for bit, and a band comes with
/// each round. Stopped, its shards are freed in the workers.
#[test]
fn an_ensemble_in_the_workers_is_the_frames() {
    let mut frame = Lab::from_preset("fig-3.4.15");
    frame.start_ensemble(big_ensemble()).unwrap();
    let pool = Backwards::new(false);
    let workers = pool.workers.clone();
    let mut pooled = Lab::from_preset("fig-3.4.15");
    pooled.set_pool(Some(Box::new(pool)));
    pooled.start_ensemble(big_ensemble()).unwrap();
    assert_eq!(pooled.ensemble().unwrap().away().map(|a| a.0), Some(3), "split over the three workers");
    assert!(pooled.ensemble().unwrap().members().is_none() && frame.ensemble().unwrap().members().is_some());
    run_frames(&mut frame);
    run_frames(&mut pooled);
    let (f, p) = (frame.ensemble().unwrap(), pooled.ensemble().unwrap());
    // This pool answers within the frame: the members are at the sleigh's time.
    assert_eq!((p.t(), p.len()), (pooled.t(), f.len()));
    assert_eq!(p.rows(), f.rows());
    assert_eq!(p.away().unwrap().1, 7, "the start's round, then one a frame");
    assert_eq!(p.bands.back(), f.bands.back());
    assert!(workers.borrow().iter().all(|w| w.shards.len() == 1));
    pooled.stop_ensemble();
    pooled.frame(0.05, web_time::Duration::from_secs(5));
    assert!(workers.borrow().iter().all(|w| w.shards.is_empty()), "the shards were dropped");
}

/// An ensemble started before a worker has loaded runs in the frame, then
/// moves to the workers once one has, replaying its live edits there; when
/// the workers fail its members come back to the frame. Each time it is
/// where the frame's own ensemble is.
#[test]
fn an_ensemble_moves_to_the_workers_and_back_where_the_frames_would_be() {
    struct Late(Backwards, Rc<RefCell<bool>>);
    impl Pool for Late {
        fn workers(&self) -> usize {
            3
        }
        fn ready(&self) -> usize {
            if *self.1.borrow() { 3 } else { 0 }
        }
        fn submit_to(&mut self, worker: usize, id: u64, job: String) {
            self.0.submit_to(worker, id, job);
        }
        fn poll(&mut self) -> Vec<(u64, Answer)> {
            self.0.poll()
        }
    }
    let mut frame = Lab::from_preset("fig-3.4.15");
    frame.start_ensemble(big_ensemble()).unwrap();
    run_frames(&mut frame);
    let loaded = Rc::new(RefCell::new(false));
    let mut pooled = Lab::from_preset("fig-3.4.15");
    pooled.set_pool(Some(Box::new(Late(Backwards::new(false), loaded.clone()))));
    pooled.start_ensemble(big_ensemble()).unwrap();
    run_frames(&mut pooled);
    assert!(pooled.ensemble().unwrap().away().is_none(), "no worker has loaded");
    *loaded.borrow_mut() = true;
    pooled.playing = false;
    pooled.frame(0.05, web_time::Duration::from_secs(5));
    let (f, p) = (frame.ensemble().unwrap(), pooled.ensemble().unwrap());
    assert!(p.away().is_some(), "moved to the workers");
    assert_eq!(p.rows(), f.rows(), "the edit replayed at its time");
    // New workers take the members, and fall over at once: the members
    // come back, at the sleigh's time.
    pooled.set_pool(Some(Box::new(Backwards::new(true))));
    pooled.playing = true;
    frame.frame(0.05, web_time::Duration::from_secs(5));
    pooled.frame(0.05, web_time::Duration::from_secs(5));
    let failure = pooled.take_pool_failure().expect("a notice");
    assert!(failure.contains("the ensemble go on in the frame"), "{failure}");
    let (f, p) = (frame.ensemble().unwrap(), pooled.ensemble().unwrap());
    assert!(p.members().is_some());
    assert_eq!(p.rows(), f.rows());
}
