//! Which flag changes what went wrong. The libraries' messages say what is wrong in their own
//! terms (they are also read by the viewer and other front ends, which have no flags); the CLI
//! adds the flag to change.

use interlock_design::DesignError;
use interlock_solver::SolveError;

/// The flag to change for a solver error, if one helps.
pub fn solver(e: &SolveError) -> Option<&'static str> {
    match e {
        SolveError::GraphTooLarge { .. } => Some("raise --max-configs"),
        SolveError::TimeLimit { .. } => Some("raise --time-limit"),
        _ => None,
    }
}

/// Whether `err` is a time limit that came first (exit 1: the task, not the input, failed).
pub fn is_time_limit(err: &anyhow::Error) -> bool {
    use interlock_deform::{VoxelizeError, VoxelizeMeshError};
    err.chain().any(|e| {
        matches!(e.downcast_ref::<VoxelizeMeshError>(), Some(VoxelizeMeshError::Stopped))
            || matches!(
                e.downcast_ref::<VoxelizeMeshError>(),
                Some(VoxelizeMeshError::Voxelize(VoxelizeError::Stopped))
            )
            || matches!(e.downcast_ref::<VoxelizeError>(), Some(VoxelizeError::Stopped))
            || matches!(e.downcast_ref::<interlock_print::PrintError>(), Some(interlock_print::PrintError::Stopped(_)))
            || matches!(
                e.downcast_ref::<SolveError>(),
                Some(SolveError::TimeLimit { .. } | SolveError::Cancelled { .. })
            )
    })
}

/// Whether `err` is a cluster run that lost another process (exit 1: the task failed; a
/// design's best so far stays written).
pub fn is_lost_peer(err: &anyhow::Error) -> bool {
    err.chain().any(|e| matches!(e.downcast_ref(), Some(interlock_cluster::ClusterError::LostPeer { .. })))
}

/// The flag to change for `err` or any error in its chain, if one helps.
pub fn of(err: &anyhow::Error) -> Option<&'static str> {
    if is_time_limit(err) {
        return Some("raise --time-limit");
    }
    err.chain().find_map(|e| {
        if let Some(s) = e.downcast_ref::<SolveError>() {
            return solver(s);
        }
        // The mesh voxeliser's error wraps the grid's transparently, so look at both.
        let voxelize = e.downcast_ref::<interlock_deform::VoxelizeError>().or_else(|| {
            match e.downcast_ref::<interlock_deform::VoxelizeMeshError>() {
                Some(interlock_deform::VoxelizeMeshError::Voxelize(v)) => Some(v),
                _ => None,
            }
        });
        if let Some(v) = voxelize {
            return match v {
                interlock_deform::VoxelizeError::CannotSpan { .. } => {
                    Some("give those as --dims, or use --resolution N")
                }
                interlock_deform::VoxelizeError::BadSize(_) => Some("change --dims or --resolution"),
                _ => None,
            };
        }
        if let Some(p) = e.downcast_ref::<interlock_print::PrintError>() {
            use interlock_print::{PrintError, PrintOption};
            return match p {
                PrintError::BadOption { option: PrintOption::Tolerance, .. } => Some("change --tolerance"),
                PrintError::BadOption { option: PrintOption::VoxelMm, .. } => Some("change --voxel-mm"),
                PrintError::BadOption { option: PrintOption::Bevel, .. } => Some("change --bevel or --tolerance"),
                PrintError::BadOption { option: PrintOption::Layout, .. } => Some("check --layout and --voxel-mm"),
                PrintError::Layout(_) => Some("a larger --layout or a smaller --voxel-mm"),
                _ => None,
            };
        }
        if let Some(interlock_cluster::ClusterError::Mismatch) = e.downcast_ref() {
            return Some("give every process the same command but for --process");
        }
        if let Some(interlock_cluster::ClusterError::BadSpec { option, .. }) = e.downcast_ref() {
            use interlock_cluster::ClusterSetting;
            return Some(match option {
                ClusterSetting::Process => "change --process",
                ClusterSetting::Workers => "change --workers",
                ClusterSetting::Lines => "change --lines",
            });
        }
        match e.downcast_ref::<DesignError>()? {
            DesignError::TooFewPieces(_) | DesignError::TooManyPieces { .. } => Some("change --pieces"),
            DesignError::BadLevel(_) | DesignError::GraphWithoutLevel => Some("change --level"),
            DesignError::NodesWithoutGraph => Some("add --graph big or --graph small"),
            _ => None,
        }
    })
}

/// `message`, with the flag to change in brackets when there is one.
pub fn with(message: String, hint: Option<&str>) -> String {
    match hint {
        Some(h) => format!("{message} ({h})"),
        None => message,
    }
}
