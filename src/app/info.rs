//! The "About the model" panel: the sleigh, the blade, the fluid's added mass, the
//! internal mass and the equations, from MODEL.md, for a student who has not read
//! the dissertation.

use eframe::egui;

/// Sections: a heading and paragraphs. Equations are plain Unicode text, shown in
/// monospace when a paragraph starts with "    " (four spaces).
pub const SECTIONS: &[(&str, &[&str])] = &[
    (
        "The sleigh",
        &[
            "A Chaplygin sleigh is a rigid body resting on the plane at one point P, where a knife-edge blade \
             touches the ground. Here the body is a uniform elliptic plate of mass M with semi-axes A (along its \
             body axis f1) and B (along f2).",
            "The pose is the contact point P = (x, y) and the heading θ, the angle of the blade direction \
             e1 = (cos θ, sin θ) from the X axis; e2 = (−sin θ, cos θ) points across the blade.",
            "The blade is mounted at an angle α (alpha) to the body axis: e1 = cos α f1 + sin α f2. The ellipse's \
             centre, the plate's centre of mass, is C = P + a f1 + b f2: the offsets a and b are measured in the \
             body's own axes (for alpha = 0, a is along the blade and b across it).",
            "The sliders A, B, a, b, alpha and M set these, also while the sleigh runs.",
        ],
    ),
    (
        "The blade",
        &[
            "The velocity of P is described in the blade frame: ω = θ' is the turning rate, u the speed along e1 \
             and v the speed across it.",
            "The sleigh can turn about P and slide along its blade, but it cannot slip sideways: v = 0, that is",
            "    −x' sin θ + y' cos θ = 0",
            "This is a nonholonomic constraint: it restricts velocities, not positions. Like a skate, the sleigh \
             can still reach any place and heading, by turning and sliding forward.",
            "The blade pushes sideways on the body but does no work, so it neither adds nor removes energy. Even \
             so, motions settle: with the mass held, a sleigh set spinning ends up going round a circle or along \
             a line.",
        ],
    ),
    (
        "The fluid",
        &[
            "The sleigh moves in an ideal fluid: no viscosity, no vortices, at rest far away. The fluid does not \
             touch the internal mass.",
            "To move the plate the fluid around it must move too, so the plate acts heavier. For an ellipse the \
             fluid adds mass mA to motion along f1, mB to motion along f2, and a moment of inertia J_F to turning \
             (Kirchhoff's added masses):",
            "    mA  = eps M B / A                  (= π ρ_F B²)",
            "    mB  = eps M A / B                  (= π ρ_F A²)",
            "    J_F = eps M (A² − B²)² / (8 A B)   (= π ρ_F (A² − B²)² / 8)",
            "Here eps is the fluid's density ρ_F as a multiple of the plate's, ρ = M / (π A B): eps = 0 is a \
             vacuum, eps = 1 the dissertation's fluid.",
            "When A > B, mB > mA: the plate is easier to push along its long axis than across it, so the inertia \
             depends on the direction of motion relative to the body's shape.",
            "With the blade along a principal axis (alpha = 0 or 90°), sliding forward drags fluid only along the \
             blade. With a rotated blade it drags fluid across it too: the coupling I23 = (mB − mA) sin α cos α is \
             not zero (for A ≠ B), and that is why such a sleigh ends on a circle instead of a line.",
        ],
    ),
    (
        "The internal mass",
        &[
            "A point mass m slides along the blade line inside the body, at P + r e1. Its momentum along the \
             blade is p_r = m (u + r').",
            "On the free spring it is held by the potential U(r) = k r² / 2, with its rest position r = 0 \
             directly above the contact point.",
            "Driven, an actuator moves it towards a target r_target, critically damped at rate wn:",
            "    r'' = wn² (r_target − r) − 2 wn r'",
            "There is no thrust from outside. Moving m shifts the centre of mass of the whole (the green dot) \
             along the blade and changes the coupling I13 = I13(0) + m r between turning and the momentum across \
             the blade; the blade's sideways push does the rest. This is how the mass steers the sleigh.",
        ],
    ),
    (
        "Energy and momenta",
        &[
            "The kinetic energy adds the plate, the fluid and the internal mass. V_C is the velocity of the centre \
             C, with components V1 along f1 and V2 along f2, and V_m the velocity of the mass:",
            "    T = ½ M |V_C|² + ½ I_C ω²  +  ½ (mA V1² + mB V2² + J_F ω²)  +  ½ m |V_m|²",
            "    I_C = M (A² + B²) / 4",
            "The momenta in the plots are p1 = ∂T/∂ω (angular) and p2 = ∂T/∂u (along the blade). The momentum \
             across the blade, p3 = ∂T/∂v, is not free: on the constraint p3 = I13 ω + I23 u.",
            "On the free spring the total energy E = T + U is conserved.",
            "Driven, the actuator does work W = ∫ F r' dt on the system, E' = F r', so E − W is what stays \
             constant. The readout 'E drift since change' is the relative change of E − W.",
        ],
    ),
    (
        "The equations",
        &[
            "With ξ = (ω, u, v), T = ½ ξ^T I(r) ξ + m r' u + ½ m r'², where the locked inertia is",
            "    I(r) = J^T D J + m [[r², 0, r], [0, 1, 0], [r, 0, 1]]",
            "    J = [[1, 0, 0], [−b, cos α, −sin α], [a, sin α, cos α]]",
            "    D = diag(I_C + J_F, M + mA, M + mB)",
            "J maps (ω, u, v) to (ω, V1, V2). The entries the equations use are",
            "    I11 = I_C + J_F + (M + mA) b² + (M + mB) a² + m r²",
            "    I12 = (M + mB) a sin α − (M + mA) b cos α",
            "    I22 = (M + mA) cos² α + (M + mB) sin² α + m",
            "    I13 = (M + mB) a cos α + (M + mA) b sin α + m r",
            "    I23 = (mB − mA) sin α cos α",
            "On the free spring, the velocities follow from the momenta by",
            "    [[I11, I12, 0], [I12, I22, m], [0, m, m]] (ω, u, r') = (p1, p2, p_r)",
            "    p3 = I13 ω + I23 u",
            "and the momenta and the pose evolve by",
            "    p1' = −p3 u      p2' = p3 ω      p_r' = m r ω² − k r",
            "    θ' = ω      x' = u cos θ      y' = u sin θ",
            "Driven, r(t) is given: the p_r row is dropped, and",
            "    [[I11, I12], [I12, I22]] (ω, u) = (p1, p2 − m r')",
            "    E' = F r',   F = d/dt(m (u + r')) − m r ω² + k r",
            "With no fluid (eps = 0), no offsets and alpha = 0 these are the dissertation's equations (2.2.4).",
        ],
    ),
    (
        "Holding the mass still",
        &[
            "With r fixed (r' = 0, or m = 0) the motion is known exactly. Write ξ = (ω, u), \
             K = [[I11, I12], [I12, I22]] and c = (I13, I23), so that p3 = c · ξ and E = ½ ξ^T K ξ. Then",
            "    K ξ' = p3 (−u, ω)",
            "    ξ(t) = s X_perp sech(κ (t − t0)) + X_inf tanh(κ (t − t0))",
            "    X_perp ∝ K⁻¹ c,   X_inf ∝ (−I23, I13),   each scaled so that X^T K X = 2E",
            "    κ = √(2E c^T K⁻¹ c / det K)",
            "s is the sign of p3 at t = 0, and t0 places the start on the curve: \
             tanh(−κ t0) = ξ(0)^T K X_inf / (2E).",
            "As t goes to +∞ every motion tends to X_inf, where p3 = 0: a uniform circle of radius",
            "    R = u / ω = −I13 / I23",
            "travelled with u of the sign of I13, or a straight line when I23 = 0 (no fluid, or a blade along a \
             principal axis). As t goes to −∞ the motion comes from −X_inf.",
            "The mass enters only through I11 = I11(0) + m r² and I13 = I13(0) + m r, so where it is held sets \
             the final curvature 1/R = −I23 / (I13(0) + m r). Moving it across I13 = 0 reverses the direction of \
             travel: this is the lever for steering.",
            "The classical sleigh (no fluid, m = 0, b = alpha = 0) is Bloch's:",
            "    u = V tanh(κ (t − t0)),   ω = ω_max sech(κ (t − t0))",
            "    κ = a M V / I_P,   I_P = I_C + M a²,   V = √(2E / M)",
        ],
    ),
    (
        "Reading the app",
        &[
            "The scene shows the ellipse with its axes f1 and f2, the blade at P as a yellow arrow along e1, \
             the internal mass as a red disc (on a zigzag spring in free mode) and the centre of mass of plate \
             and mass as a green dot.",
            "The trail is the path of the contact point P; it fades over the 'trail length'. The motion backward \
             in time from the initial conditions (t from t_start up to 0, as the dissertation's figures show it) \
             is the dashed grey line; 'past' sets how far back it goes.",
            "With the mass held still, a dashed green circle (or line) shows where the sleigh is heading; a \
             'what if' twin, started from the same state with one change, runs in orange beside it.",
            "The plots show E(t) (vertical lines mark changes), p1, p2 and r against time (with r_target when \
             driven), and the p1–p2 phase plane, where a motion with the mass held runs into a point: its \
             limiting circle or line.",
            "Initial conditions are given as in the dissertation's captions: p1, p2 and r0 (and r_dot0) at \
             t = 0. The readout 'constraint' is the sideways slip −x' sin θ + y' cos θ, zero up to rounding.",
            "Clicking the scene hands the mass to a controller that moves its target to bring P to that spot, \
             using the lever above; the arrow keys or the r slider steer by hand.",
        ],
    ),
];

/// Draws the sections (collapsing headers, the first open).
pub fn show(ui: &mut egui::Ui) {
    for (k, (heading, paragraphs)) in SECTIONS.iter().enumerate() {
        egui::CollapsingHeader::new(*heading).default_open(k == 0).show(ui, |ui| {
            for p in *paragraphs {
                if let Some(eq) = p.strip_prefix("    ") {
                    ui.monospace(eq);
                } else {
                    ui.label(*p);
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::SECTIONS;

    /// Every word of the whole text (split at anything but letters, digits and '_').
    fn words() -> Vec<&'static str> {
        SECTIONS
            .iter()
            .flat_map(|(h, ps)| std::iter::once(*h).chain(ps.iter().copied()))
            .flat_map(|s| s.split(|c: char| !(c.is_alphanumeric() || c == '_')))
            .filter(|w| !w.is_empty())
            .collect()
    }

    #[test]
    fn every_section_has_a_heading_and_text() {
        assert!(!SECTIONS.is_empty());
        for (heading, paragraphs) in SECTIONS {
            assert!(!heading.trim().is_empty());
            assert!(!paragraphs.is_empty(), "{heading}");
            for p in *paragraphs {
                let body = p.strip_prefix("    ").unwrap_or(*p);
                assert!(!body.trim().is_empty(), "{heading}: an empty paragraph");
                assert_eq!(body, body.trim_start(), "{heading}: indent other than four spaces: {p:?}");
            }
        }
        let mut headings: Vec<_> = SECTIONS.iter().map(|(h, _)| *h).collect();
        headings.sort_unstable();
        headings.dedup();
        assert_eq!(headings.len(), SECTIONS.len(), "headings repeat");
    }

    #[test]
    fn names_the_symbols_the_ui_uses() {
        let words = words();
        for name in ["A", "B", "a", "b", "alpha", "M", "m", "k", "eps", "r", "p1", "p2", "wn", "r0"] {
            assert!(words.contains(&name), "the text never names {name}");
        }
    }

    #[test]
    fn paragraphs_are_short() {
        for (heading, paragraphs) in SECTIONS {
            for p in *paragraphs {
                assert!(p.chars().count() <= 400, "{heading}: a paragraph of {} characters", p.chars().count());
            }
        }
    }
}
