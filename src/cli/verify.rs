//! `regmap verify FILE --map NAME`: rebuild the map from a space-model OBJ and prove it.

use super::{CliError, print_json};
use regmap::catalog::Catalogue;
use regmap::regular::RegularMap;
use regmap::verify::{ExpectedMap, obj, verify};
use std::path::PathBuf;

/// Prove from the file alone that a space model carries the named map.
///
/// Reads an OBJ whose triangles are grouped `g face_<i>` and whose map edges are `l` polylines
/// grouped `g edge_<j>`; cuts the surface along the edges into faces, rebuilds vertices, edges and
/// flags with the involutions a (other end), b (next edge around the vertex in the same face
/// corner) and c (other side), and checks every relator of the map, the flag count (2 × order),
/// a single orbit, disk faces and the counts V, E, F. Exit status 0 only if all hold.
#[derive(clap::Args)]
pub struct VerifyArgs {
    /// The space model, e.g. output/R7.1/surface.obj.
    file: PathBuf,
    /// The map it should carry, e.g. R7.1 or R3.1'.
    #[arg(long)]
    map: String,
    /// Print the verification as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: VerifyArgs) -> Result<(), CliError> {
    let map = Catalogue::shipped().find(&args.map)?;
    super::refuse_chiral(map, "verification")?;
    let shown = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::input(format!("cannot read {shown}: {e}")))?;
    let surface = obj::parse(&text, &shown).map_err(|e| CliError::input(e.to_string()))?;
    let regular = RegularMap::build(map)?;
    let expected = ExpectedMap::of(&regular);
    let v = verify(&surface.cells, &expected);
    if args.json {
        print_json(&v)?;
    } else {
        say!(
            "{shown}: V {} E {} F {}, {} flags; faces are disks: {}; relators hold: {}; one orbit: {}",
            v.vertices,
            v.edges,
            v.faces,
            v.flags,
            v.faces_are_disks,
            v.relators_hold,
            v.one_orbit
        )?;
    }
    if v.is_proof() {
        if !args.json {
            say!("{shown} carries {}: proved", map.name())?;
        }
        Ok(())
    } else {
        Err(CliError::failure(format!(
            "{shown} does not carry {}: {}",
            map.name(),
            v.problems.join("; ")
        )))
    }
}
