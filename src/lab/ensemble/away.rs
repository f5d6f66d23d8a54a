//! An ensemble's members in the workers: one shard of them in each, made and
//! advanced by jobs the lab posts in order ([`ShardJob`]), so each worker's
//! members see the sleigh's time and its live edits in the order the frame's
//! would. The lab asks for the sleigh's time round after round (two rounds
//! ahead, so a worker never idles between the page's frames) and shows a
//! round once every shard has answered it.

use std::collections::VecDeque;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::explore::shard::{Row, ShardJob, read_rows};
use crate::sim::motion::edit::Edit;
use crate::sim::{Scenario, Tolerance};

/// Rounds asked and not yet shown at most.
pub const ROUNDS_AHEAD: usize = 2;

/// Shard numbers are the page's own, across ensembles: a late answer for an
/// ensemble gone finds no shard of the new one.
static NEXT_SHARD: AtomicU64 = AtomicU64::new(1);

/// A job for a worker, and whether its answer is a round's rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Post {
    pub worker: usize,
    pub job: ShardJob,
    /// `Some((shard, round))` when the answer is that round's rows.
    pub rows: Option<(u64, u64)>,
}

/// One shard: its number, its worker, and its members' place in the rows.
struct Span {
    id: u64,
    worker: usize,
    rows: Range<usize>,
}

/// A round asked: its time and each shard's rows as they come.
struct Round {
    number: u64,
    t: f64,
    parts: Vec<Option<Vec<Row>>>,
}

pub struct Away {
    spans: Vec<Span>,
    rounds: VecDeque<Round>,
    next_round: u64,
    /// The latest time asked for.
    t_asked: f64,
    /// Jobs not yet posted, in order.
    outbox: Vec<Post>,
    /// Rounds shown since the members went away.
    pub shown: u64,
}

impl Away {
    /// The members `ks` (their numbers in `spec`) split over `workers`: each
    /// shard is made, replays the live edits in `log` at their times, and is
    /// asked for `t`, the sleigh's time.
    pub fn new(
        base: &Scenario,
        spec: &EnsembleSpec,
        tol: Tolerance,
        ks: &[usize],
        workers: usize,
        log: &[(f64, Edit)],
        t: f64,
    ) -> Self {
        let workers = workers.clamp(1, ks.len().max(1));
        let mut away = Away {
            spans: Vec::new(),
            rounds: VecDeque::new(),
            next_round: 0,
            t_asked: 0.0,
            outbox: Vec::new(),
            shown: 0,
        };
        for w in 0..workers {
            let rows = (ks.len() * w / workers)..(ks.len() * (w + 1) / workers);
            // The shard's numbers run from its first member to the next shard's.
            let from = if w == 0 { 0 } else { ks[rows.start] };
            let to = ks.get(rows.end).copied().unwrap_or(spec.n);
            let id = NEXT_SHARD.fetch_add(1, Ordering::Relaxed);
            away.post(w, ShardJob::make(id, base, spec, from..to, tol), None);
            for &(te, edit) in log {
                away.post(w, ShardJob::Advance { shard: id, t: te }, None);
                away.post(w, ShardJob::Edit { shard: id, edit }, None);
            }
            away.spans.push(Span { id, worker: w, rows });
        }
        away.ask_round(t);
        away
    }

    fn post(&mut self, worker: usize, job: ShardJob, rows: Option<(u64, u64)>) {
        self.outbox.push(Post { worker, job, rows });
    }

    /// `job` of each shard, to its worker; their answers are round `round`'s
    /// rows when one is given.
    fn to_each(&self, job: impl Fn(u64) -> ShardJob, round: Option<u64>) -> Vec<Post> {
        let post = |s: &Span| Post { worker: s.worker, job: job(s.id), rows: round.map(|r| (s.id, r)) };
        self.spans.iter().map(post).collect()
    }

    /// Every shard to `t`, as a round whose rows are shown when all are in.
    fn ask_round(&mut self, t: f64) {
        let number = self.next_round;
        self.next_round += 1;
        let posts = self.to_each(|shard| ShardJob::Advance { shard, t }, Some(number));
        self.outbox.extend(posts);
        self.rounds.push_back(Round { number, t, parts: vec![None; self.spans.len()] });
        self.t_asked = t;
    }

    /// A round for the sleigh's time `t`, unless the workers already hold
    /// [`ROUNDS_AHEAD`] of them or have been asked for `t`.
    pub fn ask(&mut self, t: f64) {
        if t > self.t_asked && self.rounds.len() < ROUNDS_AHEAD {
            self.ask_round(t);
        }
    }

    /// A live edit at the sleigh's time `t`: the members get there first (a
    /// round of its own, asked whatever is in flight), then the edit.
    pub fn edit(&mut self, e: Edit, t: f64) {
        if t != self.t_asked {
            self.ask_round(t);
        }
        let posts = self.to_each(|shard| ShardJob::Edit { shard, edit: e }, None);
        self.outbox.extend(posts);
    }

    /// The jobs to post now, in order.
    pub fn take_posts(&mut self) -> Vec<Post> {
        std::mem::take(&mut self.outbox)
    }

    /// What to post when the ensemble goes: each shard's drop, so the workers
    /// free its members (jobs not yet posted are not needed).
    pub fn retire(self) -> Vec<Post> {
        self.to_each(|shard| ShardJob::Drop { shard }, None)
    }

    /// Whether shard `id` is one of these.
    pub fn holds(&self, id: u64) -> bool {
        self.spans.iter().any(|s| s.id == id)
    }

    /// A shard's rows for a round; the rounds every shard has answered, in
    /// order, with their time and their rows (all the members').
    pub fn accept(&mut self, shard: u64, round: u64, bytes: &[u8]) -> Result<Vec<(f64, Vec<Row>)>, String> {
        let rows = read_rows(bytes)?;
        let Some(i) = self.spans.iter().position(|s| s.id == shard) else { return Ok(Vec::new()) };
        if rows.len() != self.spans[i].rows.len() {
            let want = self.spans[i].rows.len();
            return Err(format!("shard {shard} answered {} rows for its {want} members", rows.len()));
        }
        if let Some(r) = self.rounds.iter_mut().find(|r| r.number == round) {
            r.parts[i] = Some(rows);
        }
        let mut done = Vec::new();
        while self.rounds.front().is_some_and(|r| r.parts.iter().all(Option::is_some)) {
            let r = self.rounds.pop_front().unwrap_or_else(|| unreachable!());
            done.push((r.t, r.parts.into_iter().flatten().flatten().collect()));
            self.shown += 1;
        }
        Ok(done)
    }

    /// Whether a round is asked and not yet shown.
    pub fn pending(&self) -> bool {
        !self.rounds.is_empty()
    }

    pub fn workers(&self) -> usize {
        self.spans.len()
    }
}
