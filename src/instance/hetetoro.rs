//! The public HeteTORO files (Gao et al., IROS 2023): one start/goal pair of
//! objects of many shapes per file.
