//! The top-spray granulator: the same chamber without a draft tube, a
//! distributor of one porosity, and the nozzle on the axis above the bed
//! spraying down against the fluidization air (counter-current). The
//! nozzle lance is not a wall: the particles that reach it are few, and its
//! gas is in the model as a source.

use granflow_walls::WallSet;

use crate::scene::Scene;

/// A top-spray chamber adds no wall to the shared ones.
pub fn add_walls(_scene: &Scene, _walls: &mut WallSet, _names: &mut Vec<&'static str>) {}
