use super::patterns::DirectFeed;
use super::schedule::TaskKind;
use super::*;
use crate::rig::network;

/// The symmetric rig's fast propagator on every level this CPU runs.
fn symmetric_on_every_level() -> Vec<(Isa, FastPropagator)> {
    let cfg = crate::plant::PlantConfig::default();
    let net = network::build(&cfg.rig, cfg.rig.speakers.gain).unwrap();
    Isa::available()
        .into_iter()
        .map(|isa| {
            let p = FastPropagator::with_isa(&net, cfg.internal_dt(), isa).unwrap();
            (isa, p)
        })
        .collect()
}

#[test]
fn a_pattern_pairs_units_share_their_eigenvalues_with_their_own_residuals() {
    // The cos and sin patterns of m = 1..5 have blocks equal up to the signs of their
    // basis vectors: the sin unit reuses its partner's decomposition (sign_similarity).
    // Five pairs: the eleven 76-state pattern units carry six distinct spectra, bit for
    // bit, and every unit's own residual A U - U Lambda stays at rounding level.
    let (_, p) = symmetric_on_every_level().remove(0);
    let mut spectra: Vec<Vec<(u64, u64)>> = Vec::new();
    let mut large = 0;
    for u in &p.units {
        let residual = u.residual().unwrap();
        assert!(residual < 1e-13, "residual {residual:.1e}");
        let Kind::Modal(m) = &u.kind else { continue };
        if u.states.len() != 76 {
            continue;
        }
        large += 1;
        let bits: Vec<(u64, u64)> = m
            .lam
            .iter()
            .map(|l| (l.re.to_bits(), l.im.to_bits()))
            .collect();
        if !spectra.contains(&bits) {
            spectra.push(bits);
        }
    }
    assert_eq!((large, spectra.len()), (11, 6));
}

#[test]
fn the_twelve_tube_patterns_fill_their_groups_lanes_on_every_level() {
    // Each group is as wide as the kernels' vectors or their half width, and the
    // symmetric rig's twelve pattern units fill the lanes (8 + 4 with AVX-512, not 8 + 8:
    // padded lanes cost their coefficients' bytes in every step).
    for (isa, p) in symmetric_on_every_level() {
        let widths: Vec<usize> = p.groups.iter().map(|g| g.lanes).collect();
        // Every member's noise gains are nonzero: each group steps with unit gains.
        assert!(p.groups.iter().all(|g| g.unit_noise), "{isa:?}");
        let members: usize = p.groups.iter().map(|g| g.members.len()).sum();
        assert_eq!(members, N_TUBES, "{isa:?}");
        assert_eq!(widths.iter().sum::<usize>(), N_TUBES, "{isa:?}: {widths:?}");
        for &w in &widths {
            assert!(
                w == isa.lanes() || Some(w) == isa.half_lanes(),
                "{isa:?}: {w}"
            );
        }
    }
}

#[test]
fn a_slot_or_output_row_copied_as_one_vector_has_its_lanes_own_channels() {
    // The step copies a slot whose lanes read consecutive channels in one piece: the
    // noise and excess patterns of every group of the symmetric rig (the voltage slot
    // only where its members' speaker patterns are consecutive: members without one
    // are gathered lane by lane).
    for (isa, p) in symmetric_on_every_level() {
        let mut groups = 0;
        for t in &p.tasks {
            let TaskKind::Group {
                lanes,
                runs,
                out_runs,
                ..
            } = t.kind
            else {
                continue;
            };
            groups += 1;
            let chans = &p.io[t.inputs.0..][..kernel::LANE_IN * lanes];
            for (s, chans) in chans.chunks_exact(lanes).enumerate() {
                if let Some(c0) = runs[s] {
                    assert_eq!(chans, &(c0..c0 + lanes).collect::<Vec<_>>()[..]);
                }
            }
            assert!(runs[1].is_some() && runs[2].is_some(), "{isa:?}: {runs:?}");
            // The output rows likewise: every row of the rig's groups is a run.
            let outs = &p.io[t.outputs.0..][..t.outputs.1];
            for (r, chans) in outs.chunks_exact(lanes).enumerate() {
                let c0 = out_runs[r].unwrap_or_else(|| panic!("{isa:?}: {outs:?}"));
                assert_eq!(chans, &(c0..c0 + lanes).collect::<Vec<_>>()[..]);
            }
        }
        assert_eq!(groups, p.groups.len());
    }
}

/// A feedthrough with one input per tube in a block is applied element-wise, with the
/// bits of the list it came from; any other list stays a list.
#[test]
fn a_diagonal_feedthrough_adds_what_its_list_adds() {
    let gains: Vec<f64> = (0..N_TUBES).map(|k| 0.1 + 0.37 * k as f64).collect();
    let list: Vec<_> = (0..N_TUBES).map(|k| (k, PIN_N + k, gains[k])).collect();
    let diag = DirectFeed::from_list(list.clone());
    assert!(matches!(diag, DirectFeed::Diagonal { base: PIN_N, .. }));
    let u: [f64; N_PIN] = std::array::from_fn(|i| (i as f64 * 0.77).sin() * 1e-3);
    let y0: [f64; N_TUBES] = std::array::from_fn(|k| (k as f64).cos());
    let (mut a, mut b) = (y0, y0);
    diag.add_to(&u, &mut a);
    DirectFeed::List(list.clone()).add_to(&u, &mut b);
    for k in 0..N_TUBES {
        // Against the plain sum, by value (not only against the list's code path).
        assert_eq!(a[k].to_bits(), (y0[k] + gains[k] * u[PIN_N + k]).to_bits());
    }
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
    assert!(diag.reads(PIN_N + 11..PIN_N + 12) && !diag.reads(PIN_V..PIN_N));
    // Tubes out of order, a missing tube, a second input of one tube: lists.
    let mut swapped = list.clone();
    swapped.swap(3, 4);
    let mut short = list.clone();
    short.pop();
    let mut crossed = list.clone();
    crossed[5].1 = PIN_D + 5;
    for l in [swapped, short, crossed] {
        assert!(matches!(DirectFeed::from_list(l), DirectFeed::List(_)));
    }
    // The symmetric rig's are diagonal (its noise feedthrough), and read no voltage.
    for (isa, p) in symmetric_on_every_level() {
        for f in &p.feed {
            assert!(
                matches!(f, DirectFeed::Diagonal { base: PIN_N, .. }),
                "{isa:?}"
            );
            assert!(!f.reads(PIN_V..PIN_N));
        }
    }
}
