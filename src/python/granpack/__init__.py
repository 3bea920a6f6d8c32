# python/ owns the pybind11 module `granpack`: packings as numpy arrays, recipes, analysis.
# This file only re-exports the compiled module _granpack (docs/python.md).
"""granpack: assemble, equilibrate and characterise packings of elastic, frictional spheres.

Reduced units throughout: sphere diameter a = 1, mass of a sphere of diameter 1 = 1,
pressure P = 1, time tau = sqrt(m / (a P)). See docs/python.md for a worked example.

    p = granpack.load("packing.h5")       # or .data, .dump, .xyz
    report = granpack.analyze(p)          # dict, the JSON of `granpack analyze --json`
    granpack.save(p, "packing.vtu")       # ParaView
"""
from ._granpack import (  # noqa: F401
    FileError,
    Packing,
    __version__,
    analyze,
    backbone,
    bond_order,
    equilibrate,
    fcc_lattice,
    load,
    moduli,
    prepare,
    recipe_defaults,
    recipes,
    render,
    run_recipe,
    run_stage,
    save,
)

__all__ = [
    "FileError", "Packing", "analyze", "backbone", "bond_order", "equilibrate", "fcc_lattice",
    "load", "moduli", "recipe_defaults", "recipes", "render", "run_recipe", "run_stage", "save",
]
