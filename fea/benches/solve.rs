//! Assembly and direct solve of clamped hex20 bars at three sizes (criterion). The large sizes of the scaling
//! study run one per process through `examples/scaling.rs` and `benches/compare_calculix.sh` (peak memory).
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use fea::assembly::Assembly;
use fea::generate::{cantilever, GenElement, Generate};
use fea::material::Material;
use fea::model::Model;
use fea::solver::DirectSolver;
use nalgebra::Vector3;

fn bar(div: [usize; 3]) -> Model {
    let g = Generate::bar(1.0, 0.1, 0.1, GenElement::Hex20, div);
    let tip_load = Vector3::new(0.0, -1000.0, 0.0);
    cantilever(&g, "al", Material::al6061(), tip_load)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("hex20_bar");
    g.sample_size(10);
    for div in [[10, 2, 2], [20, 4, 4], [40, 8, 8]] {
        let m = bar(div);
        let label = format!("{}x{}x{}_{}nodes", div[0], div[1], div[2], m.nodes.len());
        g.bench_with_input(BenchmarkId::new("assemble", &label), &m, |b, m| {
            b.iter(|| Assembly::new(m).unwrap())
        });
        let a = Assembly::new(&m).unwrap();
        let f = a.load_vector(&a.nodal_loads(&m).unwrap());
        g.bench_with_input(BenchmarkId::new("cholesky_solve", &label), &a, |b, a| {
            b.iter(|| {
                let s = DirectSolver::symbolic(&a.k).unwrap();
                let mut rhs = vec![f.clone()];
                s.solve(&a.k, &a.dofs, &mut rhs).unwrap();
                rhs
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
