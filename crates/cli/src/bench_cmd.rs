//! `medialcad bench ...`: benchmarks that write CSV under `reports/` (never run in CI).
//! `bench medial`: medians over repeated runs in one process, with ratios against a reference run
//! (the bare TetGen Delaunay for the MAT: `delaunay::tetgen_tetrahedra`, the TetGen call alone,
//! without the incidence table that the MAT's own Delaunay stage adds). `bench fe`: the
//! Tet10 cantilever at several sizes, each run in a child process (`bench fe-one`) so that its
//! peak memory is its own.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use medialcad_fem::model::FeModel;
use medialcad_medial::{delaunay, medial_axis, MedialOptions};
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;

/// Which benchmark to run.
#[derive(clap::Subcommand)]
pub enum BenchCommand {
    /// Time per MAT stage on a proposal remeshed to about N triangles, and the share of the
    /// Delaunay; writes reports/bench_medial.csv.
    Medial(BenchMedialArgs),
    /// Meshing, assembly and solution times and peak memory of the Tet10 cantilever box at
    /// about N DOFs (each size in a child process); writes reports/bench_fe.csv.
    Fe(BenchFeArgs),
    /// One size of `bench fe` in this process; prints one JSON line (used by `bench fe`).
    #[command(hide = true)]
    FeOne(BenchFeOneArgs),
}

/// Options of `medialcad bench medial`.
#[derive(clap::Args)]
pub struct BenchMedialArgs {
    /// Proposal (closed mesh).
    pub input: PathBuf,
    /// Remesh to about this many triangles first.
    #[arg(long, default_value_t = 200_000)]
    pub triangles: usize,
    /// Repetitions; medians are reported.
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// CSV to write.
    #[arg(long, default_value = "reports/bench_medial.csv")]
    pub csv: PathBuf,
}

/// Runs a benchmark; returns the one-line summary.
pub fn run(command: &BenchCommand) -> Result<String> {
    match command {
        BenchCommand::Medial(args) => bench_medial(args),
        BenchCommand::Fe(args) => bench_fe(args),
        BenchCommand::FeOne(args) => bench_fe_one(args),
    }
}

/// Median of the values (NaN for none).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn bench_medial(args: &BenchMedialArgs) -> Result<String> {
    let raw = read_tri_mesh(&args.input)?;
    let (repaired, _) = check_and_repair(&raw, &RepairOptions::default())?;
    // Equilateral triangles of edge L have area sqrt(3)/4 L^2.
    let edge = (repaired.area() / (args.triangles as f64 * 3f64.sqrt() / 4.0)).sqrt();
    let remesh = RemeshOptions { target_edge_length: Some(edge), ..Default::default() };
    let surface = isotropic_remesh(&repaired, &remesh)?.mesh;
    let runs = args.runs.max(1);
    // The 1-minute load average when the timed runs start (the machine may be shared).
    let load = load_average();
    let mut bare = Vec::new();
    let mut total = Vec::new();
    let mut stages: Vec<(String, Vec<f64>)> = Vec::new();
    for _ in 0..runs {
        let t = Instant::now();
        delaunay::tetgen_tetrahedra(&surface.positions)?;
        bare.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let result = medial_axis(&surface, &MedialOptions::default(), &NoProgress)?;
        total.push(t.elapsed().as_secs_f64());
        for (i, (name, d)) in result.stats.timings.iter().enumerate() {
            if stages.len() <= i {
                stages.push((name.to_string(), Vec::new()));
            }
            stages[i].1.push(d.as_secs_f64());
        }
    }
    let (bare, total) = (median(bare), median(total));
    let mut csv = String::from("stage,median_s,share_of_total,ratio_to_delaunay,runs,samples,triangles,threads,load_avg\n");
    let threads = rayon::current_num_threads();
    let (samples, tris) = (surface.positions.len(), surface.triangles.len());
    let mut row = |name: &str, t: f64| {
        csv.push_str(&format!("{name},{t:.4},{:.4},{:.3},{runs},{samples},{tris},{threads},{load:.2}\n", t / total, t / bare));
    };
    row("tetgen_reference", bare);
    for (name, times) in &stages {
        row(name, median(times.clone()));
    }
    row("total", total);
    medialcad_mesh::atomic::write_atomic(&args.csv, |w| w.write_all(csv.as_bytes()))
        .with_context(|| format!("cannot write {}", args.csv.display()))?;
    Ok(format!(
        "bench medial: {samples} samples ({tris} triangles): MAT {total:.2} s = {:.2} x bare TetGen {bare:.2} s (medians of {runs}) -> {}",
        total / bare,
        args.csv.display()
    ))
}

/// Options of `medialcad bench fe`.
#[derive(clap::Args)]
pub struct BenchFeArgs {
    /// FE model of the cantilever (its mesh size is replaced per run, VTU output switched off).
    #[arg(long, default_value = "fe_models/cantilever_box.toml")]
    pub model: PathBuf,
    /// The beam's closed surface.
    #[arg(long, default_value = "fe_models/cantilever_box.stl")]
    pub geometry: PathBuf,
    /// Target DOF counts (comma-separated); the mesh size is calibrated to each.
    #[arg(long, value_delimiter = ',', default_value = "100000,300000,1000000")]
    pub dofs: Vec<usize>,
    /// Runs per size, each in a fresh child process; medians are reported.
    #[arg(long, default_value_t = 1)]
    pub runs: usize,
    /// Solver override: "auto", "cholesky" or "amg" (default: the model's).
    #[arg(long)]
    pub solver: Option<String>,
    /// Also write each size's mesh.json to DIR/<target dofs>/ (for tests/reference/bench_fe_skfem.py).
    #[arg(long, value_name = "DIR")]
    pub mesh_json_dir: Option<PathBuf>,
    /// CSV to write.
    #[arg(long, default_value = "reports/bench_fe.csv")]
    pub csv: PathBuf,
}

/// Options of `medialcad bench fe-one` (one size, in this process).
#[derive(clap::Args)]
pub struct BenchFeOneArgs {
    /// FE model of the cantilever.
    #[arg(long)]
    pub model: PathBuf,
    /// The beam's closed surface.
    #[arg(long)]
    pub geometry: PathBuf,
    /// Target DOF count.
    #[arg(long)]
    pub dofs: usize,
    /// Solver override.
    #[arg(long)]
    pub solver: Option<String>,
    /// Write results and mesh.json into this folder (default: a temporary folder, removed).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// What one `bench fe-one` run measured (its stdout JSON line).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FeBenchRow {
    /// Requested DOF count.
    pub target_dofs: usize,
    /// DOFs of the mesh (3 per node, fixed ones included).
    pub dofs: usize,
    /// Tet10 elements.
    pub elements: usize,
    /// The calibrated TetGen target edge length (mm).
    pub target_size: f64,
    /// Solver used.
    pub solver: String,
    /// CG iterations (0 for Cholesky).
    pub iterations: usize,
    /// Rayon threads.
    pub threads: usize,
    /// Meshing wall time (s).
    pub mesh_s: f64,
    /// Stiffness assembly wall time (s).
    pub assembly_s: f64,
    /// Solution wall time (s).
    pub solve_s: f64,
    /// Whole run up to the figures (s).
    pub total_s: f64,
    /// Peak resident memory of the process (VmHWM, MiB).
    pub peak_rss_mib: f64,
    /// Compliance f.u (N mm).
    pub compliance: f64,
}

/// The model file with the solver override applied and VTU output off.
fn bench_model(path: &Path, solver: Option<&str>) -> Result<FeModel> {
    let mut model = medialcad_fem::run::load_model(path)?;
    if let Some(s) = solver {
        model.solver = serde_json::from_value(serde_json::Value::String(s.to_string()))
            .map_err(|_| anyhow::anyhow!("unknown solver '{s}' (auto, cholesky or amg)"))?;
    }
    model.output.vtu = false;
    Ok(model)
}

/// DOFs (3 per node) of the mesh at `target_size`.
fn mesh_dofs(model: &FeModel, bodies: &[(String, TriMesh)], target_size: f64) -> Result<usize> {
    let mut options = model.mesh_options();
    options.target_size = Some(target_size);
    Ok(3 * medialcad_fem::meshing::mesh_bodies(bodies, &options)?.mesh.nodes.len())
}

/// Target edge length giving about `dofs` DOFs: two secant steps on DOFs ~ size^-3 from the
/// model's size (or the default).
fn calibrate_size(model: &FeModel, bodies: &[(String, TriMesh)], dofs: usize) -> Result<f64> {
    let mut size = model.mesh.target_size.unwrap_or_else(|| medialcad_fem::meshing::default_target_size(bodies));
    for _ in 0..2 {
        let got = mesh_dofs(model, bodies, size)?;
        size *= (got as f64 / dofs as f64).cbrt();
    }
    Ok(size)
}

/// Peak resident set size of this process (VmHWM from /proc/self/status), in MiB; NaN elsewhere.
fn peak_rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// `bench fe-one`: calibrate, mesh, assemble and solve once; prints the row as JSON.
fn bench_fe_one(args: &BenchFeOneArgs) -> Result<String> {
    let mut model = bench_model(&args.model, args.solver.as_deref())?;
    let beam = read_tri_mesh(&args.geometry)?;
    let bodies = vec![("design".to_string(), beam)];
    let size = calibrate_size(&model, &bodies, args.dofs)?;
    model.mesh.target_size = Some(size);
    model.output.mesh_json = args.out.is_some();
    let scratch = std::env::temp_dir().join(format!("medialcad-bench-fe-{}", std::process::id()));
    let out = args.out.clone().unwrap_or_else(|| scratch.clone());
    let report = medialcad_fem::run::run_fe(&model, &bodies, &out, &NoProgress)?;
    if args.out.is_none() {
        let _ = std::fs::remove_dir_all(&scratch);
    }
    let row = FeBenchRow {
        target_dofs: args.dofs,
        dofs: report.nodes * 3,
        elements: report.elements,
        target_size: size,
        solver: report.solver.clone(),
        iterations: report.iterations.iter().copied().max().unwrap_or(0),
        threads: rayon::current_num_threads(),
        mesh_s: report.mesh_time_s,
        assembly_s: report.assembly_time_s,
        solve_s: report.solve_time_s,
        total_s: report.total_time_s,
        peak_rss_mib: peak_rss_mib(),
        compliance: report.cases.first().map_or(f64::NAN, |c| c.compliance),
    };
    Ok(serde_json::to_string(&row)?)
}

/// Runs `bench fe-one` in a child process of this executable and parses its JSON line.
fn run_child(args: &BenchFeArgs, dofs: usize, out: Option<&Path>) -> Result<FeBenchRow> {
    let exe = std::env::current_exe().context("cannot find the medialcad executable")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["-q", "bench", "fe-one", "--dofs", &dofs.to_string()])
        .arg("--model").arg(&args.model)
        .arg("--geometry").arg(&args.geometry);
    if let Some(s) = &args.solver {
        cmd.args(["--solver", s]);
    }
    if let Some(dir) = out {
        cmd.arg("--out").arg(dir);
    }
    let output = cmd.output().context("cannot run the bench fe-one child")?;
    if !output.status.success() {
        anyhow::bail!("bench fe-one --dofs {dofs} failed: {}", String::from_utf8_lossy(&output.stderr).trim());
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout.lines().last().unwrap_or_default();
    serde_json::from_str(line).with_context(|| format!("bench fe-one printed no result row: '{line}'"))
}

/// The 1-minute load average (from /proc/loadavg; NaN elsewhere).
fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(f64::NAN)
}

/// Header of reports/bench_fe.csv (tests/reference/bench_fe_skfem.py appends rows of the same form).
const FE_CSV_HEADER: &str = "tool,target_dofs,dofs,elements,solver,iterations,threads,mesh_s,assembly_s,solve_s,total_s,peak_rss_mib,compliance,runs,load_avg";

/// One CSV row of medians over the runs of one size.
fn fe_csv_row(rows: &[FeBenchRow], load: f64) -> String {
    let med = |f: fn(&FeBenchRow) -> f64| median(rows.iter().map(f).collect());
    let r = &rows[0];
    format!(
        "medialcad,{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.3},{:.0},{:.9e},{},{:.2}",
        r.target_dofs, r.dofs, r.elements, r.solver, r.iterations, r.threads,
        med(|r| r.mesh_s), med(|r| r.assembly_s), med(|r| r.solve_s), med(|r| r.total_s),
        med(|r| r.peak_rss_mib), r.compliance, rows.len(), load
    )
}

/// `bench fe`: every size in child processes, medians to the CSV.
fn bench_fe(args: &BenchFeArgs) -> Result<String> {
    bench_model(&args.model, args.solver.as_deref())?;
    let mut csv = format!("{FE_CSV_HEADER}\n");
    let mut summary = Vec::new();
    for &dofs in &args.dofs {
        let load = load_average();
        let mut rows = Vec::new();
        for run in 0..args.runs.max(1) {
            let dir = args.mesh_json_dir.as_ref().filter(|_| run == 0).map(|d| d.join(dofs.to_string()));
            rows.push(run_child(args, dofs, dir.as_deref())?);
        }
        let line = fe_csv_row(&rows, load);
        eprintln!("{line}");
        csv.push_str(&line);
        csv.push('\n');
        let r = &rows[0];
        summary.push(format!("{} DOFs {:.1} s {:.0} MiB", r.dofs, median(rows.iter().map(|r| r.total_s).collect()), r.peak_rss_mib));
    }
    if let Some(dir) = args.csv.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    medialcad_mesh::atomic::write_atomic(&args.csv, |w| w.write_all(csv.as_bytes()))
        .with_context(|| format!("cannot write {}", args.csv.display()))?;
    Ok(format!("bench fe: {} -> {}", summary.join("; "), args.csv.display()))
}
