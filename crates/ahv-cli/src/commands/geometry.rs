//! `ahv geometry`: summary, mesh export and three-view of the vehicle (or a user mesh).

use std::path::{Path, PathBuf};

use ahv::geometry::{Geometry, Mesh, export, stl};
use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};

use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// `ahv geometry` subcommands.
#[derive(Debug, Subcommand)]
pub enum GeometryCommand {
    /// Panel count, areas per component, volume, bounding box and the engine flow path
    Summary(SummaryArgs),
    /// Write the mesh as binary STL, VTK (with component ids) or OBJ
    Export(ExportArgs),
    /// Draw the front, side and top views with the main dimensions (SVG)
    ThreeView(ThreeViewArgs),
}

/// Where the surface comes from.
#[derive(Debug, Args)]
pub struct Source {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// A user mesh (ASCII or binary STL, metres) instead of a generated vehicle
    #[arg(long, value_name = "FILE.stl", conflicts_with = "vehicle")]
    mesh: Option<PathBuf>,
    /// Refuse a --mesh with a defect (open, non-manifold, inverted, duplicated faces, several
    /// solids) instead of warning
    #[arg(long, requires = "mesh")]
    strict: bool,
}

/// Flags of `ahv geometry summary`.
#[derive(Debug, Args)]
pub struct SummaryArgs {
    #[command(flatten)]
    source: Source,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Mesh file formats.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// Binary STL
    Stl,
    /// Legacy VTK polydata with a component_id cell field
    Vtk,
    /// Wavefront OBJ with one group per component
    Obj,
}

/// Flags of `ahv geometry export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    source: Source,
    /// File format
    #[arg(long)]
    format: Format,
    /// Output file (written atomically: nothing is left behind on failure)
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

/// Flags of `ahv geometry three-view`.
#[derive(Debug, Args)]
pub struct ThreeViewArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Output SVG file
    #[arg(long, value_name = "FILE.svg")]
    out: PathBuf,
}

/// Reads an STL user mesh; a missing file is bad input. Each defect of the body is a
/// warning on stderr, or with `strict` the error.
pub fn read_mesh(path: &Path, strict: bool) -> anyhow::Result<Mesh> {
    let bytes = crate::input::read(path, "mesh file", ahv::io::limits::MESH_FILE)?;
    let (mesh, defects) =
        stl::read_stl_checked(&bytes).with_context(|| format!("'{}'", path.display()))?;
    if strict && !defects.is_empty() {
        return Err(anyhow::anyhow!(
            "mesh file '{}': {} (--strict)",
            path.display(),
            defects.join("; ")
        ));
    }
    for d in &defects {
        eprintln!("warning: mesh file '{}': {d}", path.display());
    }
    Ok(mesh)
}

enum Surface {
    Vehicle(Box<Geometry>),
    User(Box<Mesh>),
}

impl Surface {
    fn load(source: &Source) -> anyhow::Result<Surface> {
        Ok(match &source.mesh {
            Some(path) => Surface::User(Box::new(read_mesh(path, source.strict)?)),
            None => {
                let d = source.vehicle.load()?;
                Surface::Vehicle(Box::new(Geometry::new(&d)?))
            }
        })
    }

    fn mesh(&self) -> &Mesh {
        match self {
            Surface::Vehicle(g) => &g.mesh,
            Surface::User(m) => m,
        }
    }
}

/// Runs an `ahv geometry` subcommand.
pub fn run(cmd: &GeometryCommand) -> anyhow::Result<()> {
    match cmd {
        GeometryCommand::Summary(args) => summary(args),
        GeometryCommand::Export(args) => {
            let surface = Surface::load(&args.source)?;
            let mesh = surface.mesh();
            let mut bytes = Vec::new();
            match args.format {
                Format::Stl => export::write_stl(mesh, &mut bytes)?,
                Format::Vtk => export::write_vtk(mesh, &[], &mut bytes)?,
                Format::Obj => export::write_obj(mesh, &mut bytes)?,
            }
            write_atomic(&args.out, &bytes)
        }
        GeometryCommand::ThreeView(args) => {
            let d = args.vehicle.load()?;
            let g = Geometry::new(&d)?;
            write_atomic(
                &args.out,
                ahv_report::three_view::three_view(&g, &d).as_bytes(),
            )
        }
    }
}

fn summary(args: &SummaryArgs) -> anyhow::Result<()> {
    let surface = Surface::load(&args.source)?;
    let mesh = surface.mesh();
    let flow_path = match &surface {
        Surface::Vehicle(g) => Some(&g.flow_path),
        Surface::User(_) => None,
    };
    let s = ahv::study::geometry::summary(mesh, flow_path);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    println!("panels            {}", s.panels);
    println!("vertices          {}", s.vertices);
    println!("closed, outward   {}", if s.closed { "yes" } else { "NO" });
    println!("total area        {:.3} m²", s.total_area_m2);
    println!("planform area     {:.3} m²", s.planform_area_m2);
    println!("volume            {:.3} m³", s.volume_m3);
    println!(
        "bounding box      x {:.3}…{:.3}, y {:.3}…{:.3}, z {:.3}…{:.3} m",
        s.bbox_min_m[0],
        s.bbox_max_m[0],
        s.bbox_min_m[1],
        s.bbox_max_m[1],
        s.bbox_min_m[2],
        s.bbox_max_m[2]
    );
    println!("wetted area by component:");
    for c in &s.wetted_area_m2 {
        println!("  {:<16}{:>10.3} m²", c.component, c.area_m2);
    }
    if let Some(f) = &s.flow_path {
        println!("engine flow path:");
        println!("  ramp angle τ1   {:.3}°", f.ramp_angle_deg);
        println!(
            "  cowl lip        x {:.3} m, z {:.3} m",
            f.cowl_lip_x_m, f.cowl_lip_z_m
        );
        println!(
            "  inlet height    {:.3} m × width {:.3} m",
            f.inlet_height_m, f.width_m
        );
        println!(
            "  nozzle exit     x {:.3} m, height {:.3} m",
            f.exit_x_m, f.exit_height_m
        );
    }
    Ok(())
}
