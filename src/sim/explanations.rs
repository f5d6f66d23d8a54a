//! Teaching texts for the presets: what each dissertation figure shows and what to
//! look for in the running sleigh. Kept apart from the parameter table so the
//! numbers and the prose can be read (and reviewed) separately.
//!
//! The numbers quoted (radii, rates, momenta) follow from MODEL.md with each
//! preset's parameters: the held-mass limit circle R = -I13/I23 (a straight line
//! when I23 = 0), and direct integration for the runs with the mass on its spring.

/// A short text for the preset `name`: what the figure shows, what to watch for.
pub fn for_preset(name: &str) -> Option<&'static str> {
    Some(match name {
        "fig-3.4.1" => {
            "The simplest case: a circular body (A = B = 1) with the blade at its centre (a = b = 0) and no \
             internal mass. The momentum across the blade, p3, is then zero, so ω and u stay constant and the \
             contact point runs round a circle of radius u/ω = 0.25 at steady speed. The fluid matters even \
             here: it adds mass M to motion along the blade but nothing to rotation, so for the same p1 and \
             p2 the circle has half the radius it would have in vacuum (eps = 0). This run covers t from −2 \
             to 2, about two thirds of a turn."
        }
        "fig-3.4.2" => {
            "The same circular, balanced sleigh as fig 3.4.1, run twice as long (t from −4 to 4). With ω = 1 \
             one lap takes 2π ≈ 6.3 time units, so now the path closes and retraces itself. With the blade at \
             the centre and no internal mass nothing ever changes p1 or p2: the motion is a uniform circle \
             forever, forward and backward in time alike. Watch θ grow at a steady rate and the p1–p2 plot \
             stay a single point."
        }
        "fig-3.4.3" => {
            "Now the body is an ellipse (A = 1.5, B = 1), still with the blade at its centre and along the \
             long axis (a = b = 0, alpha = 0), no internal mass. The ellipse stirs the fluid when it turns \
             and has less added mass along its long axis than across it, but with this blade placement p3 \
             stays zero, so the motion is again a uniform circle, here of radius about 0.57 (u ≈ 0.30, ω ≈ \
             0.53). Compare with fig 3.4.1: the shape changes the size of the circle, not the kind of motion."
        }
        "fig-3.4.4" => {
            "A circular body with the blade at its centre, now carrying a mass m = 0.2 on the spring (k = 1), \
             released at r = 1. Held still at r = 1 the mass would make I13 = m r > 0 and the sleigh would \
             end on a straight line; swinging back and forth through r = 0 it does not. Watch the path stay \
             in a narrow ring around the start for the whole run, for t < 0 as for t > 0, while the mass \
             keeps its full amplitude and ω and u wobble at the spring's rhythm."
        }
        "fig-3.4.5" => {
            "A circular body with no internal mass but with the blade moved off centre (a = 0.1, b = 0.2): \
             the classical Chaplygin sleigh, in a fluid. Now p3 is not zero: the heading θ winds through \
             about two and a half turns near t = 0, and then the sleigh settles onto a straight line. It \
             cannot end on a circle, because a circle has the same added mass in every direction, so I23 = 0. \
             For t < 0 it arrives along another straight line, travelling backwards (u < 0): u changes sign \
             like a tanh curve while ω dies away in both directions."
        }
        "fig-3.4.6" => {
            "A circular body with the blade offset (a = 0.3) and a mass m = 0.3 oscillating on the spring. \
             The offset makes I13 = 1.56 + 0.3 r, positive wherever the mass goes, so unlike fig 3.4.4 the \
             sleigh picks a direction: after turning near the start it runs off on a straight line, and for t \
             < 0 it arrives along another one. Watch the mass keep oscillating all the way: on the line it \
             only makes the speed u pulse and cannot bend the path, since with I23 = 0 and ω = 0 the momentum \
             p3 stays zero."
        }
        "fig-3.4.7" => {
            "An elliptic body (A = 1.5, B = 1) with the blade at its centre along the long axis and a mass m \
             = 0.3 on the spring: the elliptic version of fig 3.4.4. As there, I23 = 0 and I13 = m r changes \
             sign every half swing, so the sleigh neither settles on a line nor on one circle. Watch the path \
             fill a thin ring about 0.57 in radius around the start, for t > 0 and t < 0 alike, with the mass \
             oscillating at full amplitude throughout."
        }
        "fig-3.4.8" => {
            "An elliptic body (A = 1.5, B = 1) with the blade offset along the long axis (a = 0.2) and a mass \
             m = 0.4 on the spring, started with p1 = p2 = 0.5. With I23 = 0 and I13 = 1.3 + 0.4 r > 0 \
             wherever the mass goes, the sleigh turns near the start and then runs on a straight line, \
             arriving for t < 0 along another one. The mass keeps oscillating at full amplitude; on the line \
             it makes the speed u pulse but leaves the direction alone. Figs 3.4.9 and 3.4.10 follow the \
             momenta of this run."
        }
        "fig-3.4.9" => {
            "The run of fig 3.4.8 seen through the angular momentum p1 (watch the p1 plot). p1 rises to a \
             single broad peak a little before t = 0 (around t = −10) and dies away to zero in both time \
             directions, with small ripples at the spring's rhythm. Here p1 = I11 ω (b = alpha = 0 makes I12 \
             = 0), so p1 going to zero is the sleigh ceasing to turn as it settles onto its straight lines."
        }
        "fig-3.4.10" => {
            "The run of fig 3.4.8 seen through the translational momentum p2 (watch the p2 plot). p2 climbs \
             from about −0.79 in the far past to about +0.79 in the far future, rippling while the sleigh \
             turns, and is flat once it is on a line, where p2' = p3 ω vanishes even though the mass still \
             oscillates. The sign change is the sleigh going from travelling backwards (u < 0) along one line \
             to forwards along the other."
        }
        "fig-3.4.11" => {
            "An elliptic body (A = 1.5, B = 1) with the blade at its centre but turned by alpha = 0.2, and a \
             mass m = 0.6 on the spring. Because the fluid's added mass differs along and across the ellipse, \
             the turned blade makes I23 ≠ 0, and with the mass at r = 0 the limit −I13/I23 is a circle of \
             radius zero: spinning on the spot. Watch a slow S-shaped sweep of a few units between two tight \
             spirals, one for t < 0 and one for t > 0, as the mass's swing slowly dies. Reset with eps = 0 \
             (same p1, p2): I23 vanishes and the path becomes a ring like fig 3.4.7."
        }
        "fig-3.4.12" => {
            "The run of fig 3.4.11, future only (t from 0 to 200). The sleigh travels a few units along a \
             gently curving path, then curls into a tightening spiral, turning ever faster clockwise (ω < 0) \
             while the mass's oscillation, near full amplitude at first, begins to shrink. Nothing is lost (E \
             stays constant): watch the energy pass from the spring and the sliding into rotation in the r \
             plot and the omega readout."
        }
        "fig-3.4.13" => {
            "The run of fig 3.4.11 from t = 200 to 400. The contact point now stays inside a patch about 0.2 \
             across while the sleigh spins clockwise ever faster (ω from about −0.42 to −0.63), nearly \
             eighteen turns in this window; the mass's swing is down to about 0.8 and still shrinking. This \
             is the approach to the end state: spinning in place about the contact point with the mass at \
             rest at r = 0."
        }
        "fig-3.4.14" => {
            "The run of fig 3.4.11 from t = 800 to 2000: the end state. The mass's oscillation has almost \
             died out (|r| below about 0.05) and the sleigh spins clockwise on the spot at a steady ω ≈ \
             −0.68, its contact point moving by only a few hundredths. All the energy that started in the \
             spring and the sliding is now rotation, and none was dissipated: E is the same as at t = 0. \
             Watch θ grow steadily while the trail barely moves."
        }
        "fig-3.4.15" => {
            "A longer ellipse (A = 2, B = 1) with the blade at its centre turned by alpha = 1, and a heavier \
             mass (m = 1) on the spring, started with p1 = 1, p2 = 2. I23 is larger than in fig 3.4.11, and \
             the same story runs faster: the mass's swing is largest near t = 0 and dies away in both time \
             directions, while the sleigh travels a short S-shaped path between two star-shaped spirals where \
             it ends up spinning in place, counter-clockwise in the far past and clockwise in the far future, \
             at the same rate |ω| ≈ 0.72."
        }
        "fig-3.4.16" => {
            "The run of fig 3.4.15, future only (t from 0 to 200). The sleigh leaves the start on a curve a \
             few units long, then curls into a star-shaped spiral as the mass's oscillation dies (its \
             amplitude falls from 1 to below 0.2 by t = 200) and the spin settles at ω ≈ −0.72. Compare with \
             fig 3.4.12: with the larger I23 the settling here is several times faster."
        }
        "fig-3.4.17" => {
            "The run of fig 3.4.15 from t = 200 to 1000: the end state. The mass has come to rest at r = 0 \
             (its swing is below 0.02 from t = 200 on and still shrinking), the contact point stays put, and \
             the sleigh spins clockwise in place at a constant ω ≈ −0.72: with the mass at r = 0, −I13/I23 = \
             0. There is little to see in the trail; watch θ, the omega readout and the r plot instead."
        }
        "fig-3.4.18" => {
            "An elliptic body (A = 2, B = 1) with the blade both offset (a = 1, b = 0) and turned (alpha = \
             π/4), and a mass m = 1 on the spring. Now I13 is large and I23 ≠ 0, so the sleigh ends on \
             circles rather than lines or spots: forward in time it settles onto a clockwise circle of radius \
             about 3.1; backward in time it circles too, in reverse (u < 0). Watch the circle wobble as the \
             oscillating mass makes ω and u pulse (ω even changes sign briefly each cycle), and compare with \
             fig 4.4.1, the same sleigh with the mass held at r = 1."
        }
        "fig-3.4.19" => {
            "The run of fig 3.4.18, future only (t from 0 to 200). After a short approach the contact point \
             settles onto a circle of radius about 3.1, travelled clockwise, while the mass keeps oscillating \
             with only slowly shrinking amplitude. Run much longer (thousands of time units) and the swing \
             dies away while the circle shrinks towards 2.83, the radius −I13/I23 with the mass held at its \
             rest point r = 0; the circle's centre stays put."
        }
        "fig-4.2.1" => {
            "Chapter 4 replaces the spring by an actuator that puts the mass where it is told; here it stays \
             at r = 1 (for t < 0 it is held there). The blade lies along the long axis with offset a = 0.2, \
             so I23 = 0 and every held position ends on a straight line. Starting with p2 = 0 the sleigh is \
             only turning at t = 0, which makes the run symmetric: the t < 0 path is the mirror image of the \
             t > 0 path in the x axis. Watch a U-turn: it arrives backwards (u < 0) along one line and leaves \
             forwards along another, the blade turning a full 360° on the way."
        }
        "fig-4.2.2" => {
            "The run of fig 4.2.1 over a ten times longer window (t from −2000 to 2000). Each arm of the U is \
             a straight line, where every held-mass motion goes when I23 = 0, and the two arms, mirror images \
             of each other, are not quite parallel: over this distance they slowly close in and cross shortly \
             before the ends of the run. Watch omega fall to zero after the turn, leaving a steady speed u ≈ \
             0.23."
        }
        "fig-4.2.3" => {
            "The run of fig 4.2.1 (mass held at r = 1) seen through its momenta: watch the p1 and p2 plots \
             and the p1–p2 phase plot. p1, here I11 ω, is a single bump centred on t = 0 that dies away both \
             ways, and p2 = I22 u climbs like a tanh curve from about −0.91 through 0 at t = 0 to about \
             +0.91. This is the exact held-mass solution; energy conservation keeps p1²/I11 + p2²/I22 fixed, \
             so the phase plot traces half an ellipse."
        }
        "fig-4.2.4" => {
            "Fig 4.2.1's sleigh with another future: the mass sits at r = 1 for t < 0, and at t = 0 the \
             actuator moves it to r = 2. The dissertation's figure draws both futures; this preset runs the \
             alternate one, so compare it with fig-4.2.1, the r = 1 future. The past is identical, but the \
             forward arm leaves in a different direction: moving the mass changes I11 and I13 while the \
             sleigh is still turning, and it turns less before settling. Both futures are straight lines, \
             since I23 = 0 whatever r is."
        }
        "fig-4.2.5" => {
            "The complete motion with the mass at r = 1 for t < 0 and r = 2 for t > 0 (the actuator makes the \
             move within about a second). The mirror symmetry of fig 4.2.1 is broken: the arm after t = 0 \
             leaves about 0.4 rad away from where the r = 1 arm would go. The new line is as straight as the \
             old: with the blade along the body axis (alpha = 0), moving the mass changes where the sleigh \
             goes but cannot make it circle. E changes only while the mass moves, by the actuator's work."
        }
        "fig-4.2.6" => {
            "A schedule of mass positions from t = 0: r = 1, then 0.4 at t = 10, 2 at t = 30, 0.4 at t = 100 \
             and 4 at t = 250 (dashed in the plot, with switch marks). Starting with p1 = p2 = 1 the sleigh \
             turns through about 90° and then runs straight. Only the early switches, made while it is still \
             turning, change its final direction, and only by a few degrees; by t = 100 omega is essentially \
             zero, and with I23 = 0 moving the mass can no longer bend the line. Watch u dip or surge while \
             the mass moves at the late switches (p2 stays fixed)."
        }
        "fig-4.2.7" => {
            "The schedule of fig 4.2.6 run to t = 800 (the last target, r = 4, holds from t = 250 on), seen \
             through the p1, p2 and r plots. p1 decays to zero as the sleigh stops turning and p2 rises to a \
             constant (about 1.35), with slight kinks at the early switches t = 10 and 30. The switches at t \
             = 100 and 250 leave both unchanged: on the straight line p3 = 0, and p1' = −p3 u, p2' = p3 ω. \
             With alpha = 0, moving the mass steers only while the sleigh is turning."
        }
        "fig-4.4.1" => {
            "Chapter 4's sleigh with a turned blade: A = 2, B = 1, offset a = 1, alpha = π/4, mass held at r \
             = 1. The turned blade gives I23 = 1.5, so a held mass now ends on a circle of signed radius \
             −I13/I23 = −(4.24 + m r)/1.5, here −3.50: travelled clockwise (u > 0, ω < 0). For t < 0 the \
             sleigh comes off a circle of the same size travelled in reverse (u < 0). Watch the path wind \
             onto its circle as omega and u settle to constants; compare with fig 3.4.18, the same body with \
             the mass on the spring."
        }
        "fig-4.4.2" => {
            "Fig 4.4.1's sleigh with an alternate future: the mass is held at r = 1 for t < 0 and moved to r \
             = 2 at t = 0 (the dissertation draws both futures; this preset runs the new one, so compare with \
             fig-4.4.1). Since I13 = 4.24 + m r grows with r while I23 stays 1.5, the forward circle is \
             larger: radius about 4.16 instead of 3.50. This is the steering lever: where the mass is held \
             sets the curvature of the final circle, and holding it behind r ≈ −4.24 (just past the slider's \
             range) would reverse the direction of travel."
        }
        "fig-4.4.3" => {
            "The same switch as fig 4.4.2 (mass held at r = 1 for t < 0, moved to r = 2 at t = 0) but started \
             with p1 = 0, p2 = 1. The different start gives a different transient and different circle \
             centres, but the same radii, 3.50 behind and 4.16 ahead, because the limit circle −I13/I23 \
             depends only on where the mass is held, not on how the motion began. Follow the t < 0 part back \
             onto its circle and the t > 0 part forward onto the larger one."
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::for_preset;
    use crate::sim::presets::all;

    #[test]
    fn every_preset_has_a_text_of_teaching_length() {
        for p in all() {
            let text = for_preset(&p.name).unwrap_or_else(|| panic!("no teaching text for {}", p.name));
            let n = text.chars().count();
            assert!((150..=700).contains(&n), "{}: {n} characters", p.name);
            assert!(!text.contains("  "), "{}: double space (a broken line continuation?)", p.name);
            assert!(!text.contains(['*', '`', '#', '_']), "{}: plain text, no markdown", p.name);
        }
        assert_eq!(for_preset("nope"), None);
    }

    #[test]
    fn texts_are_specific_to_their_figure() {
        let texts: Vec<&str> = all().iter().filter_map(|p| for_preset(&p.name)).collect();
        for (i, a) in texts.iter().enumerate() {
            assert!(texts[i + 1..].iter().all(|b| a != b), "text {i} is repeated");
        }
    }
}
