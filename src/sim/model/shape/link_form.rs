//! A body as a link value (`body=naca4:2412:4`), written and read.

use glam::DVec2;

use super::{Body, Naca4, TensorBody};
use crate::sim::FieldError;

impl Body {
    /// The body as a link value, numbers written by `num`: `naca4:2412:4`,
    /// `polygon:0,0;3,0.4;2,1.5`, `fish:3:0.25`, `tensor:I_C:Fww,Fw1,Fw2,F11,F12,F22`, …
    pub fn to_link(&self, num: fn(f64) -> String) -> String {
        let list = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(":");
        match self {
            Body::Ellipse { .. } => "ellipse".into(),
            Body::Polygon(v) => {
                let pts: Vec<String> = v.iter().map(|p| format!("{},{}", num(p[0]), num(p[1]))).collect();
                format!("polygon:{}", pts.join(";"))
            }
            Body::Naca4(n) => match (&n.code, n.thickness) {
                (Some(code), _) => format!("naca4:{code}:{}", num(n.chord)),
                (None, t) => format!(
                    "naca4:{},{},{}:{}",
                    num(t.unwrap_or(0.12)),
                    num(n.camber.unwrap_or(0.0)),
                    num(n.camber_at.unwrap_or(0.4)),
                    num(n.chord)
                ),
            },
            Body::Joukowski { a, thickness, camber } => format!("joukowski:{}", list(&[*a, *thickness, *camber])),
            Body::Stadium { length, radius } => format!("stadium:{}", list(&[*length, *radius])),
            Body::RoundedRectangle { width, height, radius } => {
                format!("rounded_rectangle:{}", list(&[*width, *height, *radius]))
            }
            Body::Fish { length, thickness } => format!("fish:{}", list(&[*length, *thickness])),
            Body::Tensor(t) => {
                let f = t.F;
                let upper = [f[0][0], f[0][1], f[0][2], f[1][1], f[1][2], f[2][2]];
                let mut v = format!("tensor:{}:{}", num(t.I_C), upper.map(num).join(","));
                if let (Some(a), Some(b)) = (t.A, t.B) {
                    v.push_str(&format!(":{}:{}", num(a), num(b)));
                }
                v
            }
        }
    }

    /// Reads [`Body::to_link`]'s form; errors name the `body` key and say the form.
    pub fn from_link(v: &str) -> Result<Body, FieldError> {
        let form = "one of ellipse, polygon:X,Y;X,Y;X,Y…, naca4:CODE:CHORD, naca4:THICKNESS,CAMBER,CAMBER_AT:CHORD, \
                    joukowski:A:THICKNESS:CAMBER, stadium:LENGTH:RADIUS, rounded_rectangle:WIDTH:HEIGHT:RADIUS, \
                    fish:LENGTH:THICKNESS, tensor:I_C:Fww,Fw1,Fw2,F11,F12,F22[:A:B]";
        let shown: String = v.chars().take(40).collect();
        let bad = || FieldError::new("body", format!("must be {form}; got {shown:?}"));
        let num = |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(bad);
        let nums = |t: &str, sep: char| t.split(sep).map(num).collect::<Result<Vec<f64>, _>>();
        let (kind, rest) = v.split_once(':').unwrap_or((v, ""));
        let body = match kind {
            "ellipse" if rest.is_empty() => Body::Ellipse { A: 1.0, B: 1.0 },
            "polygon" => Body::Polygon(
                rest.split(';')
                    .map(|p| match nums(p, ',')?[..] {
                        [x, y] => Ok(DVec2::new(x, y)),
                        _ => Err(bad()),
                    })
                    .collect::<Result<_, _>>()?,
            ),
            "naca4" => {
                let (head, chord) = rest.split_once(':').ok_or_else(bad)?;
                let chord = num(chord)?;
                if head.contains(',') {
                    let [t, c, p] = nums(head, ',')?[..] else { return Err(bad()) };
                    Body::Naca4(Naca4 { code: None, thickness: Some(t), camber: Some(c), camber_at: Some(p), chord })
                } else {
                    Body::Naca4(Naca4 {
                        code: Some(head.to_string()),
                        thickness: None,
                        camber: None,
                        camber_at: None,
                        chord,
                    })
                }
            }
            "joukowski" => match nums(rest, ':')?[..] {
                [a, thickness, camber] => Body::Joukowski { a, thickness, camber },
                _ => return Err(bad()),
            },
            "stadium" => match nums(rest, ':')?[..] {
                [length, radius] => Body::Stadium { length, radius },
                _ => return Err(bad()),
            },
            "rounded_rectangle" => match nums(rest, ':')?[..] {
                [width, height, radius] => Body::RoundedRectangle { width, height, radius },
                _ => return Err(bad()),
            },
            "fish" => match nums(rest, ':')?[..] {
                [length, thickness] => Body::Fish { length, thickness },
                _ => return Err(bad()),
            },
            "tensor" => {
                let parts: Vec<&str> = rest.split(':').collect();
                let (ic, f, ab) = match parts[..] {
                    [ic, f] => (ic, f, None),
                    [ic, f, a, b] => (ic, f, Some((num(a)?, num(b)?))),
                    _ => return Err(bad()),
                };
                let [ww, w1, w2, f11, f12, f22] = nums(f, ',')?[..] else { return Err(bad()) };
                let f = [[ww, w1, w2], [w1, f11, f12], [w2, f12, f22]];
                Body::Tensor(TensorBody { I_C: num(ic)?, F: f, A: ab.map(|x| x.0), B: ab.map(|x| x.1) })
            }
            _ => return Err(bad()),
        };
        body.validate().map_err(|e| FieldError::new("body", format!("{}: {}", e.field, e.message)))?;
        Ok(body)
    }
}
