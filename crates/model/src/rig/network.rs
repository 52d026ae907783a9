//! The complete network (paper Fig. 4): 12 tubes (open end, microphone, grid, annulus
//! side), the annulus and 6 speakers, closed by named links. The same assembly builds the
//! symmetry blocks (one "tube" standing for a modal combination of the twelve).

use super::annulus::{annulus_ss, modes, Mode, Port};
use super::elements::{
    grid_to_annulus, heating_grid, mic_to_grid, microphone, open_end, speaker, tube_exit,
};
use super::params::{RigParams, Tube, N_SPEAKERS, N_TUBES};
use crate::lti::connect::{connect, Link};
use crate::lti::StateSpace;
use serde::Serialize;

/// State counts per block, for comparison with the paper's Table 1.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ElementOrders {
    pub open_ends: usize,
    pub mic_to_grid: usize,
    pub grids: usize,
    pub grid_to_annulus: usize,
    pub annulus: usize,
    pub speakers: usize,
}

impl ElementOrders {
    pub fn total(&self) -> usize {
        self.open_ends
            + self.mic_to_grid
            + self.grids
            + self.grid_to_annulus
            + self.annulus
            + self.speakers
    }
}

/// The linear network model. Inputs: `v_act[1..6]` (V), the grid noise sources `n[1..12]`
/// (m/s at `u_ds`) and the dead-zone excesses `d[1..12]` (m/s); outputs: `p_mic[1..12]` (Pa)
/// and the heat-release inputs `u_us[1..12]` (m/s). The state is ordered block by block:
/// 12 open ends, 12 mic-grid segments, 12 grids, 12 grid-annulus segments, annulus,
/// 6 speakers (each tube's states contiguous within its block).
#[derive(Clone, Debug)]
pub struct Network {
    pub ss: StateSpace,
    pub orders: ElementOrders,
    /// The annulus modes in state order (two states each).
    pub modes: Vec<Mode>,
}

/// A tube as seen by the assembly: its label, parameters and annulus port points.
pub struct TubeSpec<'a> {
    pub label: String,
    pub tube: &'a Tube,
    pub points: Vec<(f64, f64)>,
}

/// A speaker (or a modal combination of speakers) feeding the annulus.
pub struct SpeakerSpec {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// Input and output names of the assembled model.
pub fn v_act(label: &str) -> String {
    format!("v_act[{label}]")
}
pub fn noise(label: &str) -> String {
    format!("n[{label}]")
}
pub fn excess(label: &str) -> String {
    format!("d[{label}]")
}
pub fn p_mic(label: &str) -> String {
    format!("p_mic[{label}]")
}
pub fn u_us(label: &str) -> String {
    format!("u_us[{label}]")
}

/// Assembles tubes, annulus (the given modes) and speakers into one system.
/// `speaker_gain` is the `K` used (the paper designs with K = 1 and runs with 400).
pub fn assemble(
    p: &RigParams,
    tubes: &[TubeSpec],
    speakers: &[SpeakerSpec],
    annulus_modes: &[Mode],
    speaker_gain: f64,
) -> Result<Network, String> {
    let mut orders = ElementOrders::default();
    let mut blocks = Vec::new();
    let mut links = Vec::new();

    let mut oe = Vec::new();
    let mut mg = Vec::new();
    let mut gr = Vec::new();
    let mut ga = Vec::new();
    let mut static_blocks = Vec::new();
    for t in tubes {
        let k = &t.label;
        let pre = |s: &str| format!("t{k}.{s}.");
        oe.push(open_end(&p.radiation, t.tube, &p.gas, p.pade.open_end).prefixed(&pre("oe")));
        mg.push(mic_to_grid(t.tube, &p.gas, p.pade.mic_grid).prefixed(&pre("mg")));
        gr.push(heating_grid(t.tube).prefixed(&pre("grid")));
        ga.push(grid_to_annulus(t.tube, &p.gas, p.pade.grid_annulus).prefixed(&pre("ga")));
        static_blocks.push(tube_exit().prefixed(&pre("exit")));
        static_blocks.push(microphone(t.tube, &p.gas).prefixed(&pre("mic")));
        let l = |a: String, b: String| Link::new(a, b);
        let s = |e: &str, sig: &str| format!("t{k}.{e}.{sig}");
        links.extend([
            // open end <-> microphone <-> mic-grid segment
            l(s("mg", "g_out"), s("oe", "g")),
            l(s("oe", "f"), s("mg", "f_in")),
            l(s("oe", "f"), s("mic", "f")),
            l(s("mg", "g_out"), s("mic", "g")),
            // segment <-> grid
            l(s("mg", "f_out"), s("grid", "f_us")),
            l(s("grid", "g_us"), s("mg", "g_in")),
            l(s("ga", "g_out"), s("grid", "g_ds")),
            l(s("grid", "f_ds"), s("ga", "f_in")),
            // segment <-> exit <-> annulus
            l(s("ga", "f_out"), s("exit", "f")),
            l(s("exit", "g"), s("ga", "g_in")),
            l(format!("ann.pt[{k}]"), s("exit", "pt")),
            l(s("exit", "u"), format!("ann.u[{k}]")),
        ]);
    }
    orders.open_ends = oe.iter().map(|s| s.order()).sum();
    orders.mic_to_grid = mg.iter().map(|s| s.order()).sum();
    orders.grids = gr.iter().map(|s| s.order()).sum();
    orders.grid_to_annulus = ga.iter().map(|s| s.order()).sum();

    let tube_area_ports: Vec<Port> = tubes
        .iter()
        .map(|t| Port {
            name: format!("ann.u[{}]", t.label),
            x: 0.0,
            area: t.tube.area(),
            points: t.points.clone(),
        })
        .collect();
    let mut in_ports = tube_area_ports.clone();
    for s in speakers {
        in_ports.push(Port {
            name: format!("ann.usp[{}]", s.label),
            x: p.speakers.xsp,
            area: p.speakers.hole_area(),
            points: s.points.clone(),
        });
    }
    let out_ports: Vec<Port> = tube_area_ports
        .iter()
        .zip(tubes)
        .map(|(q, t)| Port {
            name: format!("ann.pt[{}]", t.label),
            ..q.clone()
        })
        .collect();
    let ann = annulus_ss(p, annulus_modes, &in_ports, &out_ports);
    orders.annulus = ann.order();

    let mut sp = Vec::new();
    for s in speakers {
        let j = &s.label;
        sp.push(speaker(&p.speakers, speaker_gain, p.pade.speaker).prefixed(&format!("sp{j}.")));
        links.push(Link::new(format!("sp{j}.u"), format!("ann.usp[{j}]")));
    }
    orders.speakers = sp.iter().map(|s| s.order()).sum();

    // External channels and outputs under their public names.
    let mut ext_in = Vec::new();
    let mut public_in = Vec::new();
    for s in speakers {
        ext_in.push(format!("sp{}.v", s.label));
        public_in.push(v_act(&s.label));
    }
    for t in tubes {
        let k = &t.label;
        ext_in.push(format!("t{k}.grid.n"));
        public_in.push(noise(k));
        ext_in.push(format!("t{k}.grid.d"));
        public_in.push(excess(k));
    }
    let mut sel_out = Vec::new();
    let mut public_out = Vec::new();
    for t in tubes {
        sel_out.push(format!("t{}.mic.p", t.label));
        public_out.push(p_mic(&t.label));
    }
    for t in tubes {
        sel_out.push(format!("t{}.grid.u_us", t.label));
        public_out.push(u_us(&t.label));
    }

    blocks.extend(oe);
    blocks.extend(mg);
    blocks.extend(gr);
    blocks.extend(ga);
    blocks.push(ann);
    blocks.extend(sp);
    blocks.extend(static_blocks);
    let ss = connect(&blocks, &links, &ext_in, &sel_out)?.with_names(public_in, public_out);
    Ok(Network {
        ss,
        orders,
        modes: annulus_modes.to_vec(),
    })
}

/// The complete 976-state model.
pub fn build(p: &RigParams, speaker_gain: f64) -> Result<Network, String> {
    p.validate()?;
    let tubes: Vec<TubeSpec> = (0..N_TUBES)
        .map(|k| TubeSpec {
            label: (k + 1).to_string(),
            tube: &p.tubes[k],
            points: vec![(RigParams::tube_angle(k), 1.0)],
        })
        .collect();
    let speakers: Vec<SpeakerSpec> = (0..N_SPEAKERS)
        .map(|j| SpeakerSpec {
            label: (j + 1).to_string(),
            points: vec![(RigParams::speaker_angle(j), 1.0)],
        })
        .collect();
    assemble(p, &tubes, &speakers, &modes(p), speaker_gain)
}
