//! hisrl-train: quaternion neural networks on burn (Flex CPU backend) and their export to the
//! frozen policy files that `hisrl-envs` runs in the step loop. This crate owns autodiff.
pub mod quaternion;
