//! The checks of a policy file: format and version, every tensor's shape against the layer
//! widths, finiteness, and the mirror's and normaliser's sizes.
use std::path::Path;

use super::{PolicyError, PolicyFile, FORMAT, VERSION};

impl PolicyFile {
    /// Checks format, version, shapes and finiteness; `path` names the file in errors.
    pub fn validate(&self, path: &Path) -> Result<(), PolicyError> {
        let shape = |what: String| PolicyError::Shape {
            path: path.to_path_buf(),
            what,
        };
        if self.format != FORMAT || self.version != VERSION {
            return Err(PolicyError::Version {
                path: path.to_path_buf(),
                format: self.format.clone(),
                version: self.version,
            });
        }
        // the id must agree; the hash is the one written at training time (a field added to
        // the env config since changes today's hash of the same env, so envs are compared
        // field by field, `PinnedEnv::first_difference`, never by hash)
        if let Some(env) = &self.env {
            if env.config.id != self.env_id {
                return Err(shape(format!(
                    "its pinned env is {} but env_id says {:?}",
                    env.config.id, self.env_id
                )));
            }
        }
        if self.activation != "tanh" {
            return Err(shape(format!(
                "activation {:?} (accepted: \"tanh\")",
                self.activation
            )));
        }
        if self.layers.is_empty() {
            return Err(shape("no layers".into()));
        }
        if !self.obs_dim.is_multiple_of(4) || self.obs_dim != self.layers[0].d_input {
            return Err(shape(format!(
                "obs_dim {} must be a multiple of 4 and equal layer 0 d_input {}",
                self.obs_dim, self.layers[0].d_input
            )));
        }
        for (l, layer) in self.layers.iter().enumerate() {
            if layer.d_input % 4 != 0 || layer.d_output % 4 != 0 {
                return Err(shape(format!("layer {l}: widths must be multiples of 4")));
            }
            if l > 0 && layer.d_input != self.layers[l - 1].d_output {
                return Err(shape(format!(
                    "layer {l} d_input {} != layer {} d_output {}",
                    layer.d_input,
                    l - 1,
                    self.layers[l - 1].d_output
                )));
            }
            let (ni, no) = (layer.d_input / 4, layer.d_output / 4);
            for (name, m) in [
                ("r", &layer.r),
                ("i", &layer.i),
                ("j", &layer.j),
                ("k", &layer.k),
            ] {
                if m.len() != ni || m.iter().any(|row| row.len() != no) {
                    return Err(shape(format!(
                        "layer {l} tensor `{name}` must be [{ni}][{no}]"
                    )));
                }
                if m.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(PolicyError::NonFinite {
                        path: path.to_path_buf(),
                        layer: l,
                        tensor: tensor_name(name),
                    });
                }
            }
            if layer.bias.len() != layer.d_output {
                return Err(shape(format!(
                    "layer {l} tensor `bias` must have {} entries",
                    layer.d_output
                )));
            }
            if layer.bias.iter().any(|v| !v.is_finite()) {
                return Err(PolicyError::NonFinite {
                    path: path.to_path_buf(),
                    layer: l,
                    tensor: "bias",
                });
            }
        }
        let last = self.layers[self.layers.len() - 1].d_output;
        if self.act_dim == 0 || self.act_dim > last {
            return Err(shape(format!(
                "act_dim {} must be in 1..={last}",
                self.act_dim
            )));
        }
        if self.action_scale.len() != self.act_dim || self.action_bias.len() != self.act_dim {
            return Err(shape(format!(
                "action_scale and action_bias must have {} entries",
                self.act_dim
            )));
        }
        if let Some(n) = &self.obs_norm {
            if n.mean.len() != self.obs_dim || n.var.len() != self.obs_dim {
                return Err(shape(format!(
                    "obs_norm mean and var must have {} entries",
                    self.obs_dim
                )));
            }
            if n.mean.iter().chain(&n.var).any(|v| !v.is_finite()) || n.var.iter().any(|v| *v < 0.0)
            {
                return Err(shape(
                    "obs_norm holds a non-finite mean or a negative variance".into(),
                ));
            }
        }
        if let Some(m) = &self.mirror {
            self.validate_mirror(m).map_err(shape)?;
        }
        if let Some(rest) = &self.rest_observation {
            if rest.len() != self.obs_dim || rest.iter().any(|v| !v.is_finite()) {
                return Err(shape(format!(
                    "rest_observation must hold {} finite entries",
                    self.obs_dim
                )));
            }
        }
        Ok(())
    }

    /// Checks that `m` maps this file's observations and actions onto themselves, with the
    /// action scaling and the normaliser symmetric under it.
    fn validate_mirror(&self, m: &crate::env::Mirror) -> Result<(), String> {
        if let Some(d) = m.observation.defect(self.obs_dim) {
            return Err(format!("mirror.observation: {d}"));
        }
        if let Some(d) = m.action.defect(self.act_dim) {
            return Err(format!("mirror.action: {d}"));
        }
        let a = &m.action;
        for i in 0..self.act_dim {
            let j = a.source[i];
            if self.action_scale[i] != self.action_scale[j]
                || self.action_bias[i] != a.sign[i] * self.action_bias[j]
            {
                return Err(format!(
                    "action_scale and action_bias of entries {i} and {j} are not mirror images"
                ));
            }
        }
        if let Some(n) = &self.obs_norm {
            let o = &m.observation;
            for i in 0..self.obs_dim {
                let j = o.source[i];
                if n.mean[i] != f64::from(o.sign[i]) * n.mean[j] || n.var[i] != n.var[j] {
                    return Err(format!(
                        "obs_norm entries {i} and {j} are not mirror images (a mirror-symmetric \
                         policy needs symmetric statistics)"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The `'static` name of tensor `name` (`r`, `i`, `j`, else `k`), for errors.
fn tensor_name(name: &str) -> &'static str {
    match name {
        "r" => "r",
        "i" => "i",
        "j" => "j",
        _ => "k",
    }
}
