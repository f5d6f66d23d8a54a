//! The contact-point trail: a ring of points on the CPU that counts every point it
//! was given, so the renderer, which remembers how many it has uploaded, sends only
//! the new points each frame, and catches up after frames that were not drawn.
//!
//! Slot `capacity` mirrors slot 0, so the segment from the last slot to the first
//! is an ordinary pair of neighbours in the buffer; the renderer draws segments as
//! instances reading slots i and i + 1. The lab writes it and `render` uploads it;
//! it lives here, with the lab, so the lab needs nothing from the renderer.

use glam::DVec2;

/// Points kept by default: at the thinning distance this is hours of motion.
pub const DEFAULT_CAPACITY: usize = 1 << 20;

/// The trail shared between the lab (which writes) and the renderer's prepare
/// step (which uploads); a mutex so the paint callback stays `Send + Sync`.
pub type SharedTrail = std::sync::Arc<std::sync::Mutex<Trail>>;

/// One trail point as the GPU reads it: world position and the simulated time it
/// was passed (for fading with age), and a tag (an ensemble dot's colour value
/// in [0, 1]). 16 bytes, WebGL2-friendly.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TrailPoint {
    pub x: f32,
    pub y: f32,
    pub t: f32,
    pub tag: f32,
}

/// A run of slots to upload: `points` go to slots `first..first + points.len()`.
#[derive(Clone, Debug, PartialEq)]
pub struct Upload {
    pub first: usize,
    pub points: Vec<TrailPoint>,
}

#[derive(Clone, Debug)]
pub struct Trail {
    capacity: usize,
    /// `capacity + 1` slots (the last mirrors slot 0), allocated on the first push.
    slots: Vec<TrailPoint>,
    /// Next slot to write.
    head: usize,
    len: usize,
    /// Points ever kept (not reset by a clear): the upload cursor's reference.
    written: u64,
    /// Minimum distance between kept points (world units); closer points are skipped.
    pub min_distance: f64,
    last: Option<DVec2>,
    /// Bounding box of the points since the last clear: (min, max).
    bounds: Option<(DVec2, DVec2)>,
    /// World origin the f32 positions are relative to (keeps precision far away).
    pub origin: DVec2,
}

impl Trail {
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity: capacity.max(2),
            slots: Vec::new(),
            head: 0,
            len: 0,
            written: 0,
            min_distance: 1e-3,
            last: None,
            bounds: None,
            origin: DVec2::ZERO,
        }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn bounds(&self) -> Option<(DVec2, DVec2)> {
        self.bounds
    }

    pub fn clear(&mut self) {
        self.head = 0;
        self.len = 0;
        self.last = None;
        self.bounds = None;
    }

    /// Adds the contact point at time t, unless it is within `min_distance` of the
    /// last kept point. Returns whether it was kept.
    pub fn push(&mut self, at: DVec2, t: f64) -> bool {
        if let Some(last) = self.last {
            if at.distance(last) < self.min_distance {
                return false;
            }
        } else if self.len == 0 {
            self.origin = at;
        }
        self.push_tagged(at, t, 0.0);
        true
    }

    /// Adds a point unthinned, with a tag the shader reads (an ensemble's dots
    /// keep each member's colour value there; the ensemble thins per member).
    pub fn push_tagged(&mut self, at: DVec2, t: f64, tag: f32) {
        if self.slots.is_empty() {
            self.slots = vec![TrailPoint::default(); self.capacity + 1];
        }
        let rel = (at - self.origin).as_vec2();
        let p = TrailPoint { x: rel.x, y: rel.y, t: t as f32, tag };
        self.slots[self.head] = p;
        if self.head == 0 {
            self.slots[self.capacity] = p;
        }
        self.head = (self.head + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
        self.written += 1;
        self.last = Some(at);
        let b = self.bounds.get_or_insert((at, at));
        *b = (b.0.min(at), b.1.max(at));
    }

    pub fn written(&self) -> u64 {
        self.written
    }

    /// The slots written after the first `uploaded` points, as at most three
    /// contiguous runs (the mirror slot included), and the new upload cursor.
    pub fn uploads_since(&self, uploaded: u64) -> (Vec<Upload>, u64) {
        let n = (self.written.saturating_sub(uploaded)).min(self.len as u64) as usize;
        (self.runs_of_last(n), self.written)
    }

    fn runs_of_last(&self, n: usize) -> Vec<Upload> {
        if n == 0 {
            return Vec::new();
        }
        let start = (self.head + self.capacity - n) % self.capacity;
        let mut runs = Vec::new();
        let mut push_run = |first: usize, end: usize| {
            if end > first {
                runs.push(Upload { first, points: self.slots[first..end].to_vec() });
            }
        };
        if start + n <= self.capacity {
            push_run(start, start + n);
        } else {
            push_run(start, self.capacity);
            push_run(0, start + n - self.capacity);
        }
        if start == 0 || start + n > self.capacity {
            // Slot 0 was written: its mirror too.
            push_run(self.capacity, self.capacity + 1);
        }
        runs
    }

    /// Segments to draw, as (first slot, count) runs in time order: segment i joins
    /// slots i and i + 1.
    pub fn segment_runs(&self) -> Vec<(usize, usize)> {
        if self.len < 2 {
            return Vec::new();
        }
        if self.len < self.capacity {
            return vec![(0, self.len - 1)];
        }
        // Full: the oldest point is at head, the newest at head - 1.
        if self.head == 0 {
            return vec![(0, self.capacity - 1)];
        }
        let mut runs = vec![(self.head, self.capacity - self.head)];
        if self.head >= 2 {
            runs.push((0, self.head - 1));
        }
        runs.retain(|r| r.1 > 0);
        runs
    }

    /// The kept points in time order, as world positions (the what-if twin's trail
    /// is drawn from these over the scene).
    pub fn points(&self) -> impl Iterator<Item = DVec2> + '_ {
        let start = if self.len < self.capacity { 0 } else { self.head };
        (0..self.len).map(move |k| {
            let p = self.slots[(start + k) % self.capacity];
            self.origin + DVec2::new(p.x as f64, p.y as f64)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Replays uploads into a mirror of the GPU buffer and checks every drawn
    /// segment joins consecutive points in time.
    #[test]
    fn ring_uploads_only_new_points_and_segments_follow_time() {
        let cap = 7;
        let mut trail = Trail::new(cap);
        trail.min_distance = 0.0;
        let mut gpu = vec![TrailPoint::default(); cap + 1];
        let mut cursor = 0;
        let mut t = 0.0;
        for frame in 0..40 {
            let new = frame % 4 + 1;
            for _ in 0..new {
                t += 1.0;
                trail.push(DVec2::new(t, 0.0), t);
            }
            if frame % 5 == 3 {
                continue; // a frame that was not drawn: the next one catches up
            }
            let (uploads, next) = trail.uploads_since(cursor);
            cursor = next;
            let sent: usize = uploads.iter().map(|u| u.points.len()).sum();
            assert!(sent <= 2 * 4 + 1, "frame {frame}: only the new points (and the mirror)");
            for u in uploads {
                gpu[u.first..u.first + u.points.len()].copy_from_slice(&u.points);
            }
            let mut expected_len = 0;
            for (first, count) in trail.segment_runs() {
                for i in first..first + count {
                    assert_eq!(gpu[i + 1].t - gpu[i].t, 1.0, "frame {frame}: segment {i}");
                    expected_len += 1;
                }
            }
            assert_eq!(expected_len, trail.len() - 1);
        }
    }

    #[test]
    fn thinning_skips_close_points_and_tracks_bounds() {
        let mut trail = Trail::new(100);
        trail.min_distance = 0.5;
        assert!(trail.push(DVec2::new(0.0, 0.0), 0.0));
        assert!(!trail.push(DVec2::new(0.1, 0.0), 0.1));
        assert!(trail.push(DVec2::new(1.0, -2.0), 0.2));
        assert_eq!(trail.len(), 2);
        assert_eq!(trail.bounds(), Some((DVec2::new(0.0, -2.0), DVec2::new(1.0, 0.0))));
    }

    #[test]
    fn points_come_back_in_time_order_after_wrapping() {
        let mut trail = Trail::new(4);
        trail.min_distance = 0.0;
        for k in 0..6 {
            trail.push(DVec2::new(10.0 + k as f64, 0.0), k as f64);
        }
        let xs: Vec<f64> = trail.points().map(|p| p.x).collect();
        assert_eq!(xs, vec![12.0, 13.0, 14.0, 15.0]);
    }
}
