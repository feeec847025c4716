//! Solid cantilever (hex20 and tet10, root face clamped, tip load spread over the tip face) under mesh
//! refinement: the tip deflection converges (rate measured by Richardson extrapolation over three meshes)
//! to a limit close to Timoshenko beam theory. The limit is not beam theory exactly: clamping every root node
//! in all directions restrains the Poisson contraction and warping at the root, which stiffens the solid by
//! about 1 % at this slenderness (L/h = 10); the tolerance on the limit says so.
use fea::analysis::{solve, Options};
use fea::beam::Section;
use fea::generate::{cantilever, GenElement, Generate};
use fea::material::Material;
use nalgebra::Vector3;

const L: f64 = 1.0;
const H: f64 = 0.1;
const P: f64 = 1000.0;

fn mat() -> Material {
    Material {
        e: 68.9e9,
        nu: 0.35,
        density: 0.0,
    }
}

fn tip_deflection(el: GenElement, div: [usize; 3]) -> f64 {
    let g = Generate::bar(L, H, H, el, div);
    let m = cantilever(&g, "al", mat(), Vector3::new(0.0, -P, 0.0));
    let s = solve(&m, &Options::default()).unwrap();
    -s.mean_translation(m.group("tip").unwrap()).y
}

fn timoshenko() -> f64 {
    let p = Section::Rectangle { b: H, h: H }
        .props("s", mat().nu)
        .unwrap();
    P * L.powi(3) / (3.0 * mat().e * p.iz) + P * L / (mat().g() * p.asy)
}

fn study(el: GenElement, meshes: [[usize; 3]; 3]) -> (f64, f64) {
    let d: Vec<f64> = meshes.iter().map(|&m| tip_deflection(el, m)).collect();
    let rate = ((d[1] - d[0]) / (d[2] - d[1])).abs().log2();
    let limit = d[2] + (d[2] - d[1]) / (2f64.powf(rate) - 1.0);
    let beam = timoshenko();
    println!(
        "{el:?}: tip deflections {:.6e} {:.6e} {:.6e} m; observed rate {rate:.2}; extrapolated {limit:.6e} m; Timoshenko {beam:.6e} m; limit / beam - 1 = {:+.3} %",
        d[0],
        d[1],
        d[2],
        100.0 * (limit / beam - 1.0)
    );
    // Monotone convergence from below (displacement elements are too stiff).
    assert!(d[0] < d[1] && d[1] < d[2], "{el:?}: not monotone: {d:?}");
    (rate, limit / beam - 1.0)
}

#[test]
fn hex20_cantilever_converges_to_beam_theory() {
    let (rate, rel) = study(GenElement::Hex20, [[5, 1, 1], [10, 2, 2], [20, 4, 4]]);
    // Smooth problem, quadratic elements: rate of the compliance ~ 2p = 4 away from the root corners; the
    // corner singularity of the clamped face lowers it. Accept >= 1.5, report the value.
    assert!(rate > 1.5, "rate {rate}");
    assert!(
        rel < 0.0 && rel > -0.02,
        "limit differs from Timoshenko by {rel}"
    );
}

#[test]
fn tet10_cantilever_converges_to_beam_theory() {
    let (rate, rel) = study(GenElement::Tet10, [[5, 1, 1], [10, 2, 2], [20, 4, 4]]);
    assert!(rate > 1.5, "rate {rate}");
    assert!(
        rel < 0.0 && rel > -0.02,
        "limit differs from Timoshenko by {rel}"
    );
}
