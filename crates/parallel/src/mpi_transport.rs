//! Ranks as MPI processes (rsmpi over the system's MPI): the all-to-all
//! as `MPI_Alltoall` of the byte counts, then `MPI_Alltoallv` of the
//! bytes.

use mpi::Count;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;

use crate::transport::Transport;

/// This process's rank of `MPI_COMM_WORLD`. MPI is finalised when it is
/// dropped (fields drop in order: the communicator before the universe).
pub struct MpiTransport {
    world: SimpleCommunicator,
    _universe: Universe,
}

impl MpiTransport {
    /// Initialise MPI (once per process, from the thread that then calls
    /// the collectives; `None` if it was initialised already).
    pub fn init() -> Option<Self> {
        let universe = mpi::initialize()?;
        let world = universe.world();
        Some(Self {
            world,
            _universe: universe,
        })
    }
}

fn displacements(counts: &[Count]) -> Vec<Count> {
    counts
        .iter()
        .scan(0, |at, &c| {
            let d = *at;
            *at += c;
            Some(d)
        })
        .collect()
}

impl Transport for MpiTransport {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn exchange(&self, out: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let send_counts: Vec<Count> = out.iter().map(|m| m.len() as Count).collect();
        let mut recv_counts = vec![0 as Count; self.size()];
        self.world
            .all_to_all_into(&send_counts[..], &mut recv_counts[..]);
        self.exchange_counted(out, recv_counts)
    }

    fn exchange_sized(&self, out: Vec<Vec<u8>>, lengths: &[usize]) -> Vec<Vec<u8>> {
        self.exchange_counted(out, lengths.iter().map(|&l| l as Count).collect())
    }

    fn all_gather_byte(&self, mine: u8) -> Vec<u8> {
        let mut all = vec![0u8; self.size()];
        self.world.all_gather_into(&mine, &mut all[..]);
        all
    }
}

impl MpiTransport {
    /// The all-to-all of `out` with the receive counts known.
    fn exchange_counted(&self, out: Vec<Vec<u8>>, recv_counts: Vec<Count>) -> Vec<Vec<u8>> {
        let n = self.size();
        assert_eq!(out.len(), n, "one message per rank");
        let send_counts: Vec<Count> = out.iter().map(|m| m.len() as Count).collect();
        let (send_displs, recv_displs) = (displacements(&send_counts), displacements(&recv_counts));
        // Both buffers at least one byte long: two empty slices share one
        // dangling address, which MPI reads as the send and receive
        // buffers aliased (MPI_ERR_ARG).
        let mut flat: Vec<u8> = out.concat();
        flat.push(0);
        let total: usize = recv_counts.iter().map(|&c| c as usize).sum();
        let mut buf = vec![0u8; total + 1];
        {
            let send = Partition::new(&flat[..], &send_counts[..], &send_displs[..]);
            let mut recv = PartitionMut::new(&mut buf[..], &recv_counts[..], &recv_displs[..]);
            self.world.all_to_all_varcount_into(&send, &mut recv);
        }
        recv_displs
            .iter()
            .zip(&recv_counts)
            .map(|(&d, &c)| buf[d as usize..(d + c) as usize].to_vec())
            .collect()
    }
}
