//! VTK XML files that ParaView opens: the particles as PolyData (`.vtp`,
//! one vertex per particle with its arrays), the gas as ImageData (`.vti`,
//! cell data), both with raw appended binary data, and `.pvd` collections
//! that make a time series of them.
//!
//! Hand-written rather than through a crate: the two formats take a page,
//! and the VTK crates on crates.io (vtkio 0.6, last released 2021) do not
//! write appended binary XML.

use std::fmt::Write as _;

use granflow_gas::Gas;

use crate::simulation::Simulation;

/// One data array: name, components, values (component fastest).
struct Array {
    name: String,
    components: usize,
    values: Vec<f64>,
}

/// XML header lines and the appended block for `arrays` (offsets from the
/// first byte after the `_`).
fn appended(arrays: &[Array], indent: &str, extra: &[(&str, Vec<i64>)]) -> (String, Vec<u8>) {
    let mut xml = String::new();
    let mut data = Vec::new();
    for a in arrays {
        let _ = writeln!(
            xml,
            "{indent}<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>",
            a.name,
            a.components,
            data.len()
        );
        data.extend_from_slice(&((a.values.len() * 8) as u64).to_le_bytes());
        for v in &a.values {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    for (name, ints) in extra {
        let _ = writeln!(
            xml,
            "{indent}<DataArray type=\"Int64\" Name=\"{name}\" format=\"appended\" offset=\"{}\"/>",
            data.len()
        );
        data.extend_from_slice(&((ints.len() * 8) as u64).to_le_bytes());
        for v in ints {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    (xml, data)
}

/// The particles as a `.vtp` file: points with id, radius, velocity,
/// angular velocity, and, with a spray, residence time, passes and
/// deposited suspension; with a binder, the film volume and the
/// agglomerate (the smallest particle id of its bonded set).
pub fn particles_vtp(sim: &Simulation) -> Vec<u8> {
    let p = &sim.dem().particles;
    let n = p.len();
    let mut arrays = vec![
        Array {
            name: "id".into(),
            components: 1,
            values: p.id.iter().map(|&i| i as f64).collect(),
        },
        Array {
            name: "radius".into(),
            components: 1,
            values: p.radius.clone(),
        },
        Array {
            name: "velocity".into(),
            components: 3,
            values: p.velocity.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
        },
        Array {
            name: "omega".into(),
            components: 3,
            values: p.omega.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
        },
    ];
    if let Some(s) = &sim.spray {
        let by_id = |v: &dyn Fn(usize) -> f64| -> Vec<f64> {
            p.id.iter().map(|&id| v(id as usize)).collect()
        };
        let totals = s.tracker.total_times();
        let passes = s.tracker.passes();
        arrays.push(Array {
            name: "residence_time".into(),
            components: 1,
            values: by_id(&|id| totals.get(id).copied().unwrap_or(0.0)),
        });
        arrays.push(Array {
            name: "passes".into(),
            components: 1,
            values: by_id(&|id| passes.get(id).map_or(0.0, |&k| f64::from(k))),
        });
        arrays.push(Array {
            name: "liquid".into(),
            components: 1,
            values: by_id(&|id| s.deposited.get(id).copied().unwrap_or(0.0)),
        });
    }
    if let Some(h) = &sim.heat {
        let at = |f: &dyn Fn(&granflow_psychro::WetParticle) -> f64| -> Vec<f64> {
            p.id.iter()
                .map(|&id| f(&h.particles[id as usize]))
                .collect()
        };
        arrays.push(Array {
            name: "temperature".into(),
            components: 1,
            values: at(&|w| w.temperature),
        });
        arrays.push(Array {
            name: "moisture".into(),
            components: 1,
            values: at(&|w| w.moisture()),
        });
        arrays.push(Array {
            name: "film_mass".into(),
            components: 1,
            values: at(&|w| w.film_mass),
        });
    }
    let dem = sim.dem();
    if let Some(films) = dem.films() {
        arrays.push(Array {
            name: "film_volume".into(),
            components: 1,
            values: films.to_vec(),
        });
        // Each particle's agglomerate: the smallest particle id of its
        // connected set of bonds (its own id when unbonded).
        arrays.push(Array {
            name: "agglomerate".into(),
            components: 1,
            values: dem.agglomerates().iter().map(|&l| l as f64).collect(),
        });
    }
    let points = Array {
        name: "Points".into(),
        components: 3,
        values: p.position.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
    };
    let (data_xml, mut data) = appended(&arrays, "        ", &[]);
    let (pts_xml, pts) = appended(&[points], "        ", &[]);
    let shift = data.len();
    let pts_xml = shift_offsets(&pts_xml, shift);
    data.extend_from_slice(&pts);
    let verts: Vec<i64> = (0..n as i64).collect();
    let offs: Vec<i64> = (1..=n as i64).collect();
    let (cells_xml, cells) = appended(
        &[],
        "        ",
        &[("connectivity", verts), ("offsets", offs)],
    );
    let cells_xml = shift_offsets(&cells_xml, data.len());
    data.extend_from_slice(&cells);
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n");
    let _ = writeln!(
        x,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    x.push_str("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    x.push_str(&data_xml);
    x.push_str("      </PointData>\n      <Points>\n");
    x.push_str(&pts_xml);
    x.push_str("      </Points>\n      <Verts>\n");
    x.push_str(&cells_xml);
    x.push_str(
        "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _",
    );
    let mut bytes = x.into_bytes();
    bytes.extend_from_slice(&data);
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    bytes
}

/// Add `shift` to every `offset="..."` in `xml`.
fn shift_offsets(xml: &str, shift: usize) -> String {
    let mut out = String::new();
    let mut rest = xml;
    while let Some(k) = rest.find("offset=\"") {
        let (head, tail) = rest.split_at(k + 8);
        out.push_str(head);
        let end = tail.find('"').unwrap_or(0);
        let v: usize = tail[..end].parse().unwrap_or(0);
        let _ = write!(out, "{}", v + shift);
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// The gas as a `.vti` file: per cell eps, pressure, the cell-centred
/// interstitial velocity, whether the cell is blocked, and its open volume
/// fraction (`open`: 1 - the walls' solid fraction, 0 where blocked, in the
/// mesh's interior order; left out when its length is not the cells').
pub fn gas_vti(gas: &Gas, open: &[f64]) -> Vec<u8> {
    let m = gas.mesh();
    let n = m.n();
    let (lo, h) = (m.lo(), m.h());
    let cells: Vec<usize> = m.interior_cells().collect();
    let arrays = vec![
        Array {
            name: "eps".into(),
            components: 1,
            values: cells.iter().map(|&c| gas.eps()[c]).collect(),
        },
        Array {
            name: "p".into(),
            components: 1,
            values: cells.iter().map(|&c| gas.p[c]).collect(),
        },
        Array {
            name: "u".into(),
            components: 3,
            values: cells
                .iter()
                .flat_map(|&c| {
                    let u = gas.cell_velocity(c);
                    [u.x, u.y, u.z]
                })
                .collect(),
        },
        Array {
            name: "blocked".into(),
            components: 1,
            values: cells
                .iter()
                .map(|&c| f64::from(u8::from(m.is_solid(c))))
                .collect(),
        },
    ];
    let mut arrays = arrays;
    if open.len() == cells.len() {
        arrays.push(Array {
            name: "open_fraction".into(),
            components: 1,
            values: open.to_vec(),
        });
    }
    // Scalars (temperature as T - 273.15 K is written in K).
    for sc in &gas.scalars {
        let (name, shift) = match sc.name.as_str() {
            crate::heat::TEMPERATURE => ("temperature".to_string(), granflow_psychro::film::T_REF),
            crate::heat::HUMIDITY => ("humidity".to_string(), 0.0),
            other => (other.to_string(), 0.0),
        };
        arrays.push(Array {
            name,
            components: 1,
            values: cells.iter().map(|&c| sc.values[c] + shift).collect(),
        });
    }
    let (xml, data) = appended(&arrays, "        ", &[]);
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
    let _ = writeln!(
        x,
        "  <ImageData WholeExtent=\"0 {} 0 {} 0 {}\" Origin=\"{} {} {}\" Spacing=\"{} {} {}\">",
        n[0], n[1], n[2], lo.x, lo.y, lo.z, h.x, h.y, h.z
    );
    let _ = writeln!(x, "    <Piece Extent=\"0 {} 0 {} 0 {}\">", n[0], n[1], n[2]);
    x.push_str("      <CellData Scalars=\"eps\" Vectors=\"u\">\n");
    x.push_str(&xml);
    x.push_str(
        "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _",
    );
    let mut bytes = x.into_bytes();
    bytes.extend_from_slice(&data);
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    bytes
}

/// The entries (time, file) of a `.pvd` collection written by [`pvd`];
/// lines that are not a data set are skipped.
pub fn parse_pvd(text: &str) -> Vec<(f64, String)> {
    let attr = |line: &str, key: &str| -> Option<String> {
        let start = line.find(&format!("{key}=\""))? + key.len() + 2;
        let len = line[start..].find('"')?;
        Some(line[start..start + len].to_string())
    };
    text.lines()
        .filter(|l| l.trim_start().starts_with("<DataSet"))
        .filter_map(|l| Some((attr(l, "timestep")?.parse().ok()?, attr(l, "file")?)))
        .collect()
}

/// A `.pvd` collection of `(time, file)` entries.
pub fn pvd(entries: &[(f64, String)]) -> Vec<u8> {
    let mut x = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in entries {
        let _ = writeln!(
            x,
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{f}\"/>"
        );
    }
    x.push_str("  </Collection>\n</VTKFile>\n");
    x.into_bytes()
}
