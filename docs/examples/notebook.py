# %% [markdown]
# # hertzshock in a notebook
#
# A scene, its plan, its run, the fields as xarray, and the result folder read back.
# Each `# %%` cell runs as a notebook cell (Jupyter with jupytext, VS Code, Spyder); the
# last expression of a cell is shown by its `_repr_html_`: a small table. As a script:
# `python docs/examples/notebook.py` (it writes `out/notebook/`).

# %%
import compare

scene = compare.Scene.load("fig1b")  # a built-in scene: the paper's Fig. 1(b)
plan = compare.plan(scene)  # what would run; nothing has run yet
print(repr(plan))
plan  # noqa: B018  (a notebook shows the last expression)

# %%
result = compare.run(scene)  # the lattice, the characteristics, scores, shock times
print(repr(result))
print(repr(result.lattice))
result  # noqa: B018  (shown: its headline scores)

# %% [markdown]
# The fields as one `xarray.Dataset` (what `fields.nc` holds): the continuum on the
# lattice's points beside the lattice, and their difference, for each method.

# %%
ds = compare.fields_dataset(result)
residual = ds.residual.sel({"method": "characteristics"})  # a dict: sel's own `method`
late = residual.isel(t=int(residual.notnull().any("n").values.nonzero()[0][-1]))
print(f"largest |lattice - characteristics| at t = {float(late.t):.4g}: "
      f"{float(abs(late).max()):.3g} (pulse amplitude {ds.attrs['initial_a']:g})")

# %%
paths = result.write("out/notebook")  # report.md, report.html, fields.nc, ...
again = compare.load("out/notebook")  # the same result, nothing computed
assert again.scores == result.scores
print(repr(again))
