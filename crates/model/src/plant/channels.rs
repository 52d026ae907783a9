//! The network's physical inputs and outputs, found by name once for both propagations.

use crate::lti::StateSpace;
use crate::rig::network;
use crate::rig::params::{N_SPEAKERS, N_TUBES};

/// Where each physical signal is among the network's inputs and outputs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Channels {
    /// Inputs: the speaker voltages, the noise and the dead-zone excess of each grid.
    pub(crate) v_act: [usize; N_SPEAKERS],
    pub(crate) noise: [usize; N_TUBES],
    pub(crate) excess: [usize; N_TUBES],
    /// Outputs: the microphone pressure and the upstream velocity of each tube.
    pub(crate) p_mic: [usize; N_TUBES],
    pub(crate) u_us: [usize; N_TUBES],
}

impl Channels {
    pub(crate) fn of(ss: &StateSpace) -> Result<Channels, String> {
        let missing = |name: &str| format!("network has no signal {name}");
        let input = |name: String| ss.input_index(&name).ok_or_else(|| missing(&name));
        let output = |name: String| ss.output_index(&name).ok_or_else(|| missing(&name));
        let mut c = Channels {
            v_act: [0; N_SPEAKERS],
            noise: [0; N_TUBES],
            excess: [0; N_TUBES],
            p_mic: [0; N_TUBES],
            u_us: [0; N_TUBES],
        };
        for (j, i) in c.v_act.iter_mut().enumerate() {
            *i = input(network::v_act(&(j + 1).to_string()))?;
        }
        for k in 0..N_TUBES {
            let l = (k + 1).to_string();
            c.noise[k] = input(network::noise(&l))?;
            c.excess[k] = input(network::excess(&l))?;
            c.p_mic[k] = output(network::p_mic(&l))?;
            c.u_us[k] = output(network::u_us(&l))?;
        }
        Ok(c)
    }
}
