//! Reading a 1e6-triangle STL: the revolved chamber of the paper's
//! Wurster at 1,000 segments around (about 1.0e6 triangles), parsed from
//! binary and from ASCII bytes in memory, and made into a mesh wall (the
//! edge checks and parry's BVH and pseudo-normals); every round printed.
//!
//! `cargo bench -p granflow-walls --bench stl_parse [-- ROUNDS]`

use std::time::Instant;

use granflow_walls::MeshWall;
use granflow_walls::stl::{TriangleSoup, parse, write_binary};
use granflow_walls::tessellate::revolve;

fn ascii(soup: &TriangleSoup) -> Vec<u8> {
    use std::fmt::Write;
    let mut s = String::from("solid chamber\n");
    for t in &soup.triangles {
        let [a, b, c] = t.map(|i| soup.vertices[i as usize]);
        let n = (b - a).cross(&(c - a)).normalize();
        let _ = writeln!(s, "facet normal {} {} {}\nouter loop", n.x, n.y, n.z);
        for v in [a, b, c] {
            let _ = writeln!(s, "vertex {} {} {}", v.x, v.y, v.z);
        }
        s.push_str("endloop\nendfacet\n");
    }
    s.push_str("endsolid chamber\n");
    s.into_bytes()
}

fn main() {
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(3);
    let profile = [(0.0, 0.10), (0.30, 0.15), (0.70, 0.15)];
    let soup = revolve(&profile, 1000, 0.00141).expect("a valid profile");
    let n = soup.triangles.len();
    let (bin, asc) = (write_binary(&soup), ascii(&soup));
    println!(
        "{n} triangles: binary {:.1} MB, ASCII {:.1} MB",
        bin.len() as f64 / 1e6,
        asc.len() as f64 / 1e6
    );
    println!("| round | parse binary (s) | parse ASCII (s) | mesh wall (s) |");
    println!("|---|---|---|---|");
    for r in 1..=rounds {
        let t = Instant::now();
        let b = parse(&bin, "chamber.stl").expect("parses");
        let tb = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let a = parse(&asc, "chamber.stl").expect("parses");
        let ta = t.elapsed().as_secs_f64();
        assert_eq!(a.triangles.len(), b.triangles.len());
        let t = Instant::now();
        let m = MeshWall::new("chamber", &b, false).expect("a mesh");
        let tm = t.elapsed().as_secs_f64();
        assert_eq!(m.len(), n);
        println!("| {r} | {tb:.3} | {ta:.3} | {tm:.3} |");
    }
}
