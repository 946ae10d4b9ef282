//! Prints the convergence tables of the SPH operators for every kernel in 1D, 2D and 3D
//! (1D with the 2D h/dp):
//! `cargo run --release --example convergence` (tables are CSV, one per case).
use sphwave::convergence::{
    LatticeKind, LevelErrors, RECOMMENDED_H_OVER_DP_2D, RECOMMENDED_H_OVER_DP_3D, StudyConfig,
    observed_orders, study,
};
use sphwave::kernel::{CubicSpline, Kernel, QuinticSpline, WendlandC2, WendlandC4};

fn table(name: &str, rows: &[LevelErrors]) {
    println!("\n## {name}");
    println!(
        "h,dp,particles,evaluated,interp,order,grad_plain,order,grad_diff,order,\
         grad_corr,order,laplacian,order,shepard_dev"
    );
    let col = |f: fn(&LevelErrors) -> f64| observed_orders(&rows.iter().map(f).collect::<Vec<_>>());
    let orders = [
        col(|r| r.interpolation),
        col(|r| r.gradient_plain),
        col(|r| r.gradient_difference),
        col(|r| r.gradient_corrected),
        col(|r| r.laplacian),
    ];
    for (i, r) in rows.iter().enumerate() {
        let o = |k: usize| {
            if i == 0 {
                "-".to_string()
            } else {
                format!("{:.3}", orders[k][i - 1])
            }
        };
        println!(
            "{:.5},{:.6},{},{},{:.3e},{},{:.3e},{},{:.3e},{},{:.3e},{},{:.3e},{},{:.2e}",
            r.h,
            r.dp,
            r.particles,
            r.evaluated,
            r.interpolation,
            o(0),
            r.gradient_plain,
            o(1),
            r.gradient_difference,
            o(2),
            r.gradient_corrected,
            o(3),
            r.laplacian,
            o(4),
            r.shepard_deviation
        );
    }
}

fn run<K: Kernel, const D: usize>(cfg: StudyConfig) {
    for lattice in [
        LatticeKind::Regular,
        LatticeKind::Jittered {
            amplitude: 0.1,
            seed: 42,
        },
    ] {
        let cfg = StudyConfig { lattice, ..cfg };
        match study::<f64, K, D>(&cfg) {
            Ok(rows) => table(
                &format!("{} {}D h/dp={} {:?}", K::NAME, D, cfg.h_over_dp, lattice),
                &rows,
            ),
            Err(e) => eprintln!("{}: {e}", K::NAME),
        }
    }
}

fn main() {
    let arg = |i: usize| std::env::args().nth(i).and_then(|s| s.parse::<f64>().ok());
    let c2 = |hdp: f64| StudyConfig {
        h0: 0.04,
        levels: 4,
        h_over_dp: arg(1).unwrap_or(hdp),
        eval_half_width: 0.2,
        lattice: LatticeKind::Regular,
    };
    let c3 = |hdp: f64| StudyConfig {
        h0: 0.04,
        levels: 3,
        h_over_dp: arg(2).unwrap_or(hdp),
        eval_half_width: 0.05,
        lattice: LatticeKind::Regular,
    };
    run::<WendlandC2, 1>(c2(RECOMMENDED_H_OVER_DP_2D[0]));
    run::<WendlandC4, 1>(c2(RECOMMENDED_H_OVER_DP_2D[1]));
    run::<CubicSpline, 1>(c2(RECOMMENDED_H_OVER_DP_2D[2]));
    run::<QuinticSpline, 1>(c2(RECOMMENDED_H_OVER_DP_2D[3]));
    run::<WendlandC2, 2>(c2(RECOMMENDED_H_OVER_DP_2D[0]));
    run::<WendlandC4, 2>(c2(RECOMMENDED_H_OVER_DP_2D[1]));
    run::<CubicSpline, 2>(c2(RECOMMENDED_H_OVER_DP_2D[2]));
    run::<QuinticSpline, 2>(c2(RECOMMENDED_H_OVER_DP_2D[3]));
    run::<WendlandC2, 3>(c3(RECOMMENDED_H_OVER_DP_3D[0]));
    run::<WendlandC4, 3>(c3(RECOMMENDED_H_OVER_DP_3D[1]));
    run::<CubicSpline, 3>(c3(RECOMMENDED_H_OVER_DP_3D[2]));
    run::<QuinticSpline, 3>(c3(RECOMMENDED_H_OVER_DP_3D[3]));
}
