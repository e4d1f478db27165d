"""The PySAGAS reference of ahv's mesh sensitivities (tests/validate/sensitivity.rs).

hypervehicle 0.7.1's parametric wedge (its hangar's `ParametricWedge`: a diamond section of
thickness 0.1 and chord 1 extruded over a span of 1, 2 400 triangles, which hypervehicle winds
inward — reversed here, so that the normals point out) and its vertex
sensitivities (hypervehicle's `SensitivityStudy`, finite differences of 5 %: the wedge is
linear in its parameters, so they are exact up to the STL's float32 coordinates); PySAGAS
(hypysagas 0.15.3) `OPM` — oblique shock on windward faces, Prandtl–Meyer expansion on
leeward ones, both from the freestream — at Mach 6, α = 3°, p∞ = 700 Pa, T∞ = 230 K, γ = 1.4:
the coefficients and their sensitivities (A_ref = 1 m², c_ref = 1 m, moments about the
origin), and central differences of the coefficients on wedges rebuilt at p ± 10⁻³ p.

PySAGAS's frame is x downstream, y up, z spanwise; ahv's is x aft, y starboard, z up. The
mesh and the vertex sensitivities are written in ahv's frame, (x, y, z) → (x, −z, y) (a
rotation: windings and outward normals are kept); CL, CD and Cm do not depend on the frame.

Run in a venv with `pip install hypysagas==0.15.3 hypervehicle==0.7.1`:
`python generate.py` writes wedge.stl, wedge_sensitivity.csv and reference.json here.
"""

import json
import os
import tempfile

import numpy as np
import pandas as pd
from hypervehicle.hangar import ParametricWedge
from hypervehicle.utilities import SensitivityStudy
from pysagas.cfd import OPM
from pysagas.flow import FlowState
from pysagas.geometry.parsers import STL
from pysagas.utilities import add_sens_data
from stl import mesh as stl_mesh

HERE = os.path.dirname(os.path.abspath(__file__))
PARAMETERS = {"thickness": 0.1, "chord": 1.0, "wingspan": 1.0}
MACH, AOA_DEG, P, T = 6.0, 3.0, 700.0, 230.0


def to_ahv(x, y, z):
    return x, -z, y


def outward(name):
    """The STL `name` with every triangle's winding reversed, as `outward-<name>`."""
    m = stl_mesh.Mesh.from_file(name)
    m.v1[:], m.v2[:] = m.v2.copy(), m.v1.copy()
    m.update_normals()
    v0, v1, v2 = (x.astype(np.float64) for x in (m.v0, m.v1, m.v2))
    assert np.einsum("ij,ij->", v0, np.cross(v1, v2)) > 0, "still inward"
    m.save("outward-" + name)
    return "outward-" + name


with tempfile.TemporaryDirectory() as work:
    os.chdir(work)
    study = SensitivityStudy(ParametricWedge, verbosity=0)
    study.dvdp(PARAMETERS, perturbation=5)
    study.to_csv()
    sens_name = "all_components_sensitivity.csv"
    # hypervehicle winds this wedge's triangles inward (enclosed volume −0.05 m³): reversed
    # here, for PySAGAS and ahv alike, so that the normals point out.
    stl_name = outward("Wedge-swept-0.stl")

    cells = STL.load_from_file(stl_name, verbosity=0)
    flow = FlowState(mach=MACH, pressure=P, temperature=T, aoa=AOA_DEG)
    solver = OPM(cells, verbosity=0)
    result = solver.solve(freestream=flow)
    cl, cd, cm = result.coefficients(A_ref=1.0, c_ref=1.0)
    # The cells' sensitivities in the CSV's column order, and the parameters named in that
    # order: PySAGAS 0.15.3's own loader names them in the order of a Python set, which
    # varies from run to run (string hashing is randomised), mislabelling the rows.
    csv = pd.read_csv(sens_name)
    add_sens_data(cells, csv, verbosity=0)
    order = [c[3:] for c in csv.columns[3::3]]
    sens = solver.solve_sens(
        parameters=order, cells_have_sens_data=True, freestream=flow
    )
    # Body-frame force sensitivities to wind axes (PySAGAS's body_to_wind about z).
    a = np.deg2rad(AOA_DEG)
    q = flow.q
    rows = {}
    for name in PARAMETERS:
        fx, fy = sens.f_sens.loc[name, "dFx/dp"], sens.f_sens.loc[name, "dFy/dp"]
        mz = sens.m_sens.loc[name, "dMz/dp"]
        rows[name] = {
            "dCL": float((-fx * np.sin(a) + fy * np.cos(a)) / q),
            "dCD": float((fx * np.cos(a) + fy * np.sin(a)) / q),
            "dCm": float(-mz / q),
        }

    # Central differences of PySAGAS's own coefficients on wedges rebuilt at p ± 10⁻³ p.
    def coefficients(**values):
        v = ParametricWedge(**values).create_instance()
        v.verbosity = 0
        v.generate()
        v.to_stl("fd")
        name = [f for f in os.listdir(".") if f.startswith("fd") and f.endswith(".stl")][0]
        c = STL.load_from_file(outward(name), verbosity=0)
        os.remove(name)
        os.remove("outward-" + name)
        return np.array(OPM(c, verbosity=0).solve(freestream=flow).coefficients(1.0, 1.0))

    central = {}
    for name, value in PARAMETERS.items():
        h = 1e-3 * value
        up = coefficients(**{**PARAMETERS, name: value + h})
        down = coefficients(**{**PARAMETERS, name: value - h})
        d = (up - down) / (2 * h)
        central[name] = {"dCL": float(d[0]), "dCD": float(d[1]), "dCm": float(d[2])}

    m = stl_mesh.Mesh.from_file(stl_name)
    for k in range(3):
        v = getattr(m, f"v{k}").astype(np.float64)
        x, y, z = to_ahv(v[:, 0], v[:, 1], v[:, 2])
        getattr(m, f"v{k}")[:] = np.stack([x, y, z], axis=1)
    m.update_normals()
    m.save(os.path.join(HERE, "wedge.stl"))

    data = pd.read_csv(sens_name)
    out = pd.DataFrame()
    out["x"], out["y"], out["z"] = to_ahv(data["x"], data["y"], data["z"])
    for name in PARAMETERS:
        dx, dy, dz = to_ahv(data[f"dxd{name}"], data[f"dyd{name}"], data[f"dzd{name}"])
        out[f"dxd{name}"], out[f"dyd{name}"], out[f"dzd{name}"] = dx, dy, dz
    out.to_csv(os.path.join(HERE, "wedge_sensitivity.csv"), index=False, float_format="%.17g")

with open(os.path.join(HERE, "reference.json"), "w") as f:
    json.dump(
        {
            "source": "PySAGAS (hypysagas 0.15.3) OPM on hypervehicle 0.7.1's ParametricWedge",
            "mach": MACH,
            "alpha_deg": AOA_DEG,
            "pressure_Pa": P,
            "temperature_K": T,
            "CL": float(cl),
            "CD": float(cd),
            "Cm": float(cm),
            "parameters": rows,
            "central_differences": {
                "what": "central differences of PySAGAS's coefficients on wedges rebuilt at "
                "p ± 1e-3 p (hypervehicle, float32 STL)",
                "parameters": central,
            },
        },
        f,
        indent=2,
    )
    f.write("\n")
