//! A chain description from a file: an MJCF compiled by MuJoCo, or a JSON description, read
//! without any simulator above this layer knowing which.

use std::path::Path;

use super::chain_loader::{chain_description, NotASerialChain};
use crate::dynamics::{ChainDescription, ChainError};
use crate::mujoco::{Model, MujocoError};

/// Why a chain could not be read from a file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ChainFileError {
    /// MuJoCo could not read or compile the MJCF file.
    #[error(transparent)]
    Mujoco(#[from] MujocoError),
    /// The MJCF compiled, but its joints are not a fixed-base serial chain.
    #[error(transparent)]
    NotAChain(#[from] NotASerialChain),
    /// The JSON description cannot be read or is not valid.
    #[error(transparent)]
    Description(#[from] ChainError),
}

/// The chain of the file at `path`: a JSON chain description (by its `.json` extension), or an
/// MJCF model compiled by MuJoCo (any fixed-base serial chain of hinge and slide joints; its
/// actuators are not checked).
///
/// # Errors
/// The file cannot be read or compiled, or it is not a serial chain.
pub fn read_chain_file(path: &Path) -> Result<ChainDescription, ChainFileError> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        return Ok(ChainDescription::from_json_file(path)?);
    }
    Ok(chain_description(&Model::from_xml_file(path)?)?)
}
