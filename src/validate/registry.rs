//! The registry of the ladder: every rung's id, description and function, in ladder order
//! (the rows of `strike validate` come in this order).

use super::Rung;

/// Every rung, in ladder order.
pub(super) fn all() -> Vec<Rung> {
    vec![
        Rung {
            id: "kernels",
            description: "every kernel integrates to 1 and its gradient to 0, in 1D/2D/3D",
            run: super::kernels::kernels,
        },
        Rung {
            id: "neighbours",
            description: "cell-list pairs identical to all-pair search",
            run: super::neighbours::neighbours_rung,
        },
        Rung {
            id: "sod",
            description: "Sod shock tube against the exact Riemann solution",
            run: super::sod::sod,
        },
        Rung {
            id: "flyer-hugoniot",
            description: "Mie-Grüneisen symmetric plate impact against Rankine-Hugoniot",
            run: super::flyer_hugoniot::flyer_hugoniot,
        },
        Rung {
            id: "plate-impact-matrix",
            description: "1D plate impacts of every pair of library metals at 1-8 km/s against impedance match",
            run: super::plate_impact::matrix,
        },
        Rung {
            id: "flyer-hel",
            description: "elastic precursor of an elastic-plastic plate impact at the HEL",
            run: super::flyer_hel::flyer_hel,
        },
        Rung {
            id: "spall-plate",
            description: "symmetric copper plate impact with a spall cutoff: pull-back and spall plane",
            run: super::spall_plate::spall_plate,
        },
        Rung {
            id: "tensile-rod",
            description: "a steel rod stretched at constant strain rate fragments under Grady-Kipp damage",
            run: super::tensile_rod::tensile_rod,
        },
        Rung {
            id: "jaumann-rotation",
            description: "a stressed disc in rigid rotation keeps its stress invariants",
            run: super::jaumann::jaumann_rotation,
        },
        Rung {
            id: "elastic-wave",
            description: "elastic wave speed sqrt((K + 4G/3)/rho) in uniaxial strain",
            run: super::elastic_wave::elastic_wave,
        },
        Rung {
            id: "oscillating-plate",
            description: "Gray et al. (2001) clamped elastic plate: period from thin-plate theory",
            run: super::plate::oscillating_plate,
        },
        Rung {
            id: "rings",
            description: "Gray et al. (2001) rubber rings bounce whole with artificial stress only",
            run: super::rings::rings,
        },
        Rung {
            id: "axis-expansion",
            description: "(r, z) axis: a gas cylinder in homologous expansion coasts (v_r = a r)",
            run: super::axis_expansion::axis_expansion,
        },
        Rung {
            id: "taylor-42crmo4-rz",
            description: "Taylor bar, 42CrMo4, axisymmetric, against finite elements",
            run: super::taylor_42crmo4::taylor_42crmo4,
        },
        Rung {
            id: "taylor-42crmo4-3d",
            description: "Taylor bar, 42CrMo4, 3D quarter model, against finite elements",
            run: super::taylor_42crmo4::taylor_42crmo4_3d,
        },
        Rung {
            id: "taylor-copper-rz",
            description: "Taylor bar, OFHC copper, axisymmetric, against experiment",
            run: super::taylor_copper::taylor_copper,
        },
        Rung {
            id: "tillotson-hugoniot",
            description: "Tillotson aluminium symmetric impacts at 2, 6, 10 km/s against its Hugoniot",
            run: super::tillotson_hugoniot::tillotson_hugoniot,
        },
        Rung {
            id: "taylor-copper-mushroom",
            description: "copper Taylor bar's largest diameter against converged codes (1.91 D0), three resolutions, constant h and anisotropic smoothing",
            run: super::taylor_copper_mushroom::taylor_copper_mushroom,
        },
        Rung {
            id: "taylor-copper-za",
            description: "Taylor bar, OFHC copper, Zerilli-Armstrong, rz, against experiment and JC",
            run: super::taylor_copper_za::taylor_copper_za,
        },
        Rung {
            id: "armco-plane-strain",
            description:
                "seed example (b): Armco bar on a rigid wall, plane strain, converged figures",
            run: super::armco::armco,
        },
        Rung {
            id: "hvi-al-plane-strain",
            description: "aluminium cylinder on a plate at 6180 m/s, plane strain: cloud and hole",
            run: super::hvi::plane_strain,
        },
        Rung {
            id: "hvi-al-sphere-3d",
            description:
                "aluminium sphere on a plate at 6180 m/s, 3D quarter model: cloud and hole",
            run: super::hvi::sphere_3d,
        },
        Rung {
            id: "hvi-al-sphere-rz",
            description: "the sphere on the plate in (r, z) against the 3D quarter model at equal spacing",
            run: super::hvi_rz::sphere_rz,
        },
        Rung {
            id: "hvi-al-tillotson",
            description: "Tillotson, JC strength with melt, JC damage and spall: the (r, z) and plane-strain debris clouds against the experiment",
            run: super::hvi_tillotson::hvi_tillotson,
        },
        Rung {
            id: "whipple-shield-rz",
            description: "a 4.765 mm aluminium sphere at 7 km/s through a Whipple shield in (r, z): perforated, with the Christiansen equation beside it",
            run: super::whipple::whipple,
        },
        Rung {
            id: "hvi-steel-on-al",
            description: "4340 steel projectile on an aluminium plate at 6 km/s, plane strain and 3D: runs balanced",
            run: super::hvi::steel_on_aluminium,
        },
    ]
}
