#!/usr/bin/env python3
"""Writes the bad-input corpus of BadInput.EveryCorpusFileIsRefusedWithItsMessage
(tests/unit/test_bad_input.cpp): one case file per defect, NAME.toml, and beside it NAME.expect,
one line that the message of `plunge run --check NAME.toml` must contain; the STL files the cases
read, in stl/; and the valid cases the defects are made from, in valid/ (they must pass).

Each case is a valid base case with one change, so that each file is refused for its own defect
and no other. Fragments hold file:line where the reader gives one, so a wrong line fails too.
Run it from anywhere (python3 tests/data/bad_input/make_corpus.py); it rewrites the corpus.
"""
import math
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# A free-falling 20-degree wedge on a coarse 2D grid: valid, and every kind of key is in it.
BASE = """\
# Base of the bad-input corpus (make_corpus.py): a 2D wedge in free fall on a coarse grid.
[case]
name = "bad_input_base"
description = "one defect per file"

[grid.x]
lo = -0.2
hi = 0.2
cells = 40
[grid.y]
lo = 0.0
hi = 0.01
cells = 1
[grid.z]
lo = -0.2
hi = 0.1
cells = 30

[fluids]
water_density = 998.2
air_density = 1.225

[water]
level = 0.0

[body]
type = "wedge"
deadrise_deg = 20.0
half_width = 0.1
mass = 4.6842
inertia = [1.0, 1.0, 1.0]
position = [0.0, 0.0, 0.01]
[[body.probes]]
name = "keel"
position = [0.0, 0.005, 0.01]

[motion]
mode = "free"
free_dofs = ["heave"]
velocity = [0.0, 0.0, -5.5]

[boundary]
x_lo = "velocity_inlet"
x_hi = "velocity_inlet"
z_lo = "velocity_inlet"
z_hi = "pressure_outlet"

[time]
end = 0.001
dt = 1e-5

[solver]
max_outer = 2

[output]
snapshot_interval = 0.0005
"""

# A fixed STL body on a coarse 3D grid; the file is the one defect.
STL_BASE = """\
# Base of the bad-input corpus's STL cases (make_corpus.py): a fixed STL body on a 3D grid.
[case]
name = "bad_input_stl"

[grid.x]
lo = -0.2
hi = 0.2
cells = 12
[grid.y]
lo = -0.2
hi = 0.2
cells = 12
[grid.z]
lo = -0.2
hi = 0.1
cells = 9

[water]
level = 0.0

[body]
type = "stl"
file = "stl/cube.stl"
mass = 1.0
inertia = [1.0, 1.0, 1.0]

[time]
end = 0.001
dt = 1e-4
"""


def line_of(text, needle):
    """1-based line of the first line of `text` that starts with `needle`."""
    for n, line in enumerate(text.splitlines(), 1):
        if line.startswith(needle):
            return n
    raise KeyError(needle)


def replace(text, old, new):
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


cases = {}  # name -> (text, fragment)


def case(name, text, fragment):
    assert name not in cases, name
    cases[name] = (text, fragment)


def edit(name, old, new, fragment, base=BASE):
    text = replace(base, old, new)
    case(name, text, fragment)
    return text


def at(name, text, needle, rest):
    """The fragment "NAME.toml:LINE: rest" with the line of `needle` in `text`."""
    return f"{name}.toml:{line_of(text, needle)}:" + (f" {rest}" if rest else "")


def edit_at(name, old, new, needle, rest, base=BASE):
    text = replace(base, old, new)
    case(name, text, at(name, text, needle, rest))


# ---- Defects the reader refused before (types, ranges, unknown keys, syntax, required tables).
edit_at("wrong_type_end_is_a_string", "end = 0.001", 'end = "soon"', "end =", "time.end: must be a number, not a string")
edit_at("wrong_type_cells_is_a_float", "cells = 40", "cells = 40.5", "cells = 40.5",
        "grid.x.cells: must be an integer, not a float")
edit_at("wrong_type_half_model_is_a_number", "mass = 4.6842", "mass = 4.6842\nhalf_model = 1", "half_model",
        "body.half_model: must be true or false, not a integer")
edit_at("out_of_range_negative_dt", "dt = 1e-5", "dt = -1e-5", "dt =", "time.dt: = -1e-05 is outside (0, 1e+30]")
edit_at("out_of_range_deadrise_95_deg", "deadrise_deg = 20.0", "deadrise_deg = 95", "deadrise_deg",
        "body.deadrise_deg: = 95 is outside (0, 90]")
edit_at("out_of_range_pitch_120_deg", "mass = 4.6842", "mass = 4.6842\npitch_deg = 120", "pitch_deg",
        "body.pitch_deg: = 120 is outside [-90, 90]")
edit_at("out_of_range_stretch_ratio_3", "cells = 30", "stretch_ratio = 3.0\nmax_spacing = 0.01", "stretch_ratio",
        "grid.z.stretch_ratio: = 3 is outside [1, 2]")
edit_at("out_of_range_max_outer_0", "max_outer = 2", "max_outer = 0", "max_outer", "solver.max_outer: = 0 is outside [1, 100]")
edit_at("negative_mass", "mass = 4.6842", "mass = -1.0", "mass =", "body.mass: = -1 is outside (0, 1e+30]")
edit_at("negative_inertia", "inertia = [1.0, 1.0, 1.0]", "inertia = [1.0, -1.0, 1.0]", "inertia",
        "body.inertia: moments of inertia must not be negative")
edit_at("air_denser_than_water", "air_density = 1.225", "air_density = 1200.0", "air_density",
        "fluids.air_density: must not exceed water_density")
edit_at("dt_longer_than_end", "dt = 1e-5", "dt = 0.01", "dt =", "time.dt: = 0.01 exceeds end = 0.001")
edit_at("dt_min_above_dt_max", "dt = 1e-5", "dt = 1e-5\ndt_min = 1e-3\ndt_max = 1e-4", "dt_min",
        "time.dt_min: must not exceed dt_max")
edit_at("unknown_key_cell_for_cells", "cells = 40", "cell = 40", "cell =",
        "grid.x.cell: unknown key; did you mean cells?")
edit_at("unknown_table_solverr", "[solver]", "[solverr]", "[solverr]", "solverr: unknown key")
edit_at("unknown_key_in_output", "snapshot_interval = 0.0005", "snapshot_every = 0.0005", "snapshot_every",
        "output.snapshot_every: unknown key")
edit_at("syntax_error_double_equals", "cells = 40", "cells = = 40", "cells = =", "")
# toml++ 3.3 reaches __builtin_unreachable on U+00A1..U+0499 outside a string (fuzz/README.md).
edit_at("non_ascii_character_after_a_number", "end = 0.001", "end = 0.001\u03e4", "end =",
        "a non-ASCII character (\\xCF\\xA4) outside a comment")
edit_at("non_ascii_letter_in_a_key", "cells = 40", "c\u00e9lls = 40", "c\u00e9lls",
        "a non-ASCII character (\\xC3\\xA9) outside a comment")
edit_at("non_ascii_character_in_a_string", 'description = "one defect per file"', 'description = "20\u00b0 wedge"',
        "description", "a non-ASCII character (\\xC2\\xB0) in a string: a case file may hold non-ASCII text in comments only")
edit_at("syntax_error_unclosed_string", 'name = "bad_input_base"', 'name = "bad_input_base', "name =", "")
edit("missing_grid_table", BASE[BASE.index("[grid.x]"):BASE.index("[fluids]")], "",
     "grid: is required (a table [grid] with [grid.x], [grid.y], [grid.z])")
edit("missing_grid_z", BASE[BASE.index("[grid.z]"):BASE.index("[fluids]")], "",
     "grid.z: is required (a table [grid.z])")
edit_at("missing_lo", "lo = -0.2\nhi = 0.2\ncells = 40", "hi = 0.2\ncells = 40", "[grid.x]", "grid.x.lo: is required")
edit("missing_mass", "mass = 4.6842\n", "", "body.mass: is required")
edit("missing_height_of_asymmetric_wedge", 'type = "wedge"\ndeadrise_deg = 20.0\nhalf_width = 0.1',
     'type = "asymmetric_wedge"\nbeta_left_deg = 20.0\nbeta_right_deg = 40.0', "body.height: is required")
edit_at("bad_boundary_name_wall", 'x_lo = "velocity_inlet"', 'x_lo = "wall"', "x_lo",
        'boundary.x_lo: = "wall" is not one of "wall_no_slip"')
edit_at("bad_boundary_side_name", 'x_lo = "velocity_inlet"', 'x_low = "velocity_inlet"', "x_low",
        "boundary.x_low: unknown key; did you mean x_lo?")
edit_at("bad_free_dofs_name", 'free_dofs = ["heave"]', 'free_dofs = ["heave", "bob"]', "free_dofs",
        'motion.free_dofs: "bob" is not one of surge, sway, heave, roll, pitch, yaw')
edit_at("bad_body_type", 'type = "wedge"', 'type = "sphere"', 'type = "sphere"', 'body.type: = "sphere" is not one of')
edit_at("free_without_free_dofs", 'free_dofs = ["heave"]\n', "", 'mode = "free"', 'motion.free_dofs: mode = "free" needs free_dofs')
edit("free_without_body", BASE[BASE.index("[body]"):BASE.index("[motion]")], "",
     'motion.mode: = "free" needs a [body]')
edit_at("cells_and_zones", "cells = 30", "cells = 30\n[[grid.z.zones]]\nlo = -0.02\nhi = 0.02\nspacing = 0.005", "cells = 30",
        "grid.z.cells: give either cells (uniform) or zones, not both")
edit_at("zone_outside_domain", "cells = 30", "max_spacing = 0.02\n[[grid.z.zones]]\nlo = -0.02\nhi = 0.5\nspacing = 0.005",
        "lo = -0.02", "grid.z.zones.lo: zone [-0.02, 0.5] lies outside [-0.2, 0.1]")
edit_at("overlapping_water_boxes", "level = 0.0",
        "level = 0.0\n[[water.boxes]]\nx = [-0.2, 0.0]\nz = [0.0, 0.05]\n[[water.boxes]]\nx = [-0.1, 0.1]\nz = [0.0, 0.05]",
        "x = [-0.1, 0.1]", "water.boxes.x: water boxes must not overlap each other")
edit_at("wrong_array_length_position", "position = [0.0, 0.0, 0.01]", "position = [0.0, 0.01]", "position = [0.0, 0.01]",
        "body.position: must be an array of 3 numbers")
edit_at("semi_axes_not_positive", 'type = "wedge"\ndeadrise_deg = 20.0\nhalf_width = 0.1',
        'type = "elliptic_cylinder"\nsemi_axes = [0.05, 0.0]', "semi_axes", "body.semi_axes: must be positive")
edit_at("empty_output_dir", "snapshot_interval = 0.0005", 'snapshot_interval = 0.0005\ndir = ""', "dir =",
        "output.dir: must not be empty")
edit_at("probe_name_with_a_space", 'name = "keel"', 'name = "the keel"', 'name = "the keel"',
        'body.probes.name: "the keel": use letters, digits and _ only')
# (the line of the second probe's name: computed by hand from its text)
_t = replace(BASE, 'position = [0.0, 0.005, 0.01]\n',
             'position = [0.0, 0.005, 0.01]\n[[body.probes]]\nname = "keel"\nposition = [0.0, 0.005, 0.01]\n')
_second = [n for n, l in enumerate(_t.splitlines(), 1) if l == 'name = "keel"'][1]
cases["probe_name_used_twice"] = (_t, f'probe_name_used_twice.toml:{_second}: body.probes.name: "keel" is used twice')
edit_at("probe_without_position", 'name = "keel"\nposition = [0.0, 0.005, 0.01]', 'name = "keel"', "[[body.probes]]",
        "body.probes.position: is required")
edit_at("probe_off_the_body", "position = [0.0, 0.005, 0.01]", "position = [0.15, 0.005, -0.15]", "position = [0.15",
        'body.probes.position: [[body.probes]] "keel" at (0.150000, 0.005000, -0.150000) is ')
UNDISTURBED = replace(replace(replace(BASE, "max_outer = 2", 'max_outer = 2\nvof = "undisturbed"'),
                              'x_lo = "velocity_inlet"\nx_hi = "velocity_inlet"\nz_lo = "velocity_inlet"',
                              'x_lo = "wall_free_slip"\nx_hi = "wall_free_slip"\nz_lo = "wall_no_slip"'),
                      "level = 0.0\n", "")
edit_at("vof_undisturbed_without_level", "max_outer = 2", "max_outer = 2", "vof =",
        'solver.vof: = "undisturbed" holds the interface at [water] level, which is not given', base=UNDISTURBED)

# ---- Item 1: cell counts that overflow.
edit_at("max_spacing_overflows_int", "cells = 40", "max_spacing = 1e-12", "max_spacing",
        "grid.x: max_spacing = 1e-12 on [-0.2, 0.2] needs 4e+11 cells, more than the 100000 an axis may have")
edit("zone_spacing_overflows_int", "cells = 30", "max_spacing = 0.01\n[[grid.z.zones]]\nlo = -0.02\nhi = 0.02\nspacing = 1e-10",
     "grid.z: zones' spacing = 1e-10 on [-0.2, 0.1] needs")
edit_at("cells_above_the_axis_limit", "cells = 40", "cells = 200000", "cells = 200000",
        "grid.x.cells: = 200000 is outside [1, 100000]")
edit("grid_above_2_31_cells", "cells = 40", "cells = 100000",
     f"grid: 100000 x 1 x 100000 cells make {100004 * 5 * 100004} with the ghost layers, more than the 2147483647",
     base=replace(BASE, "cells = 30", "cells = 100000"))

# ---- Item 2: run names.
for name, value, rest in [
    ("run_name_with_a_newline", r'"dam\nbreak"', 'case.name: "dam\\nbreak" holds a newline'),
    ("run_name_with_a_nul", r'"dam\u0000break"', 'case.name: "dam\\x00break" holds a NUL byte'),
    ("run_name_with_a_control_character", r'"dam\u001bbreak"', 'case.name: "dam\\x1Bbreak" holds a control character'),
    ("run_name_with_a_unicode_space", r'"dam\u00a0break"', 'case.name: "dam\\xC2\\xA0break" holds a non-ASCII character'),
    ("run_name_with_a_slash", '"runs/dam_break"', 'case.name: "runs/dam_break" holds a slash'),
    ("run_name_with_a_space", '"dam break"', 'case.name: "dam break" holds a space'),
    ("run_name_dot", '"."', 'case.name: "." is a folder of its own'),
    ("run_name_dot_dot", '".."', 'case.name: ".." is a folder of its own'),
    ("run_name_hidden", '".hidden"', 'case.name: ".hidden" starts with . (a hidden folder)'),
    ("run_name_empty", '""', 'case.name: "" is empty'),
    ("run_name_101_characters", '"' + "x" * 101 + '"', 'case.name: "' + "x" * 40 + '... (101 bytes)" is 101 characters long'),
]:
    edit_at(name, 'name = "bad_input_base"', "name = " + value, "name =", rest)

# ---- Item 4a: a typo reported as a missing key.
edit_at("key_typo_deadrise_for_deadrise_deg", "deadrise_deg = 20.0", "deadrise = 20.0", "deadrise =",
        "body.deadrise: unknown key; did you mean deadrise_deg?")
edit_at("key_typo_half_widht", "half_width = 0.1", "half_widht = 0.1", "half_widht",
        "body.half_widht: unknown key; did you mean half_width?")
edit_at("key_typo_mas_for_mass", "mass = 4.6842", "mas = 4.6842", "mas =", "body.mas: unknown key; did you mean mass?")
edit("key_typo_gird_for_grid", "[grid.x]", "[gird.x]", "gird: unknown key; did you mean grid?",
        base=replace(replace(BASE, "[grid.y]", "[gird.y]"), "[grid.z]", "[gird.z]"))

# ---- Item 5: nonsense that was accepted.
edit_at("water_box_outside_the_domain", "level = 0.0", "level = 0.0\n[[water.boxes]]\nx = [0.5, 0.6]\nz = [-0.2, 0.0]",
        "x = [0.5", "water.boxes.x: = [0.5, 0.6] lies wholly outside the domain's x = [-0.2, 0.2]")
edit_at("velocity_inlet_without_water_level", "[water]\nlevel = 0.0\n", "", 'x_lo = "velocity_inlet"',
        'boundary.x_lo: = "velocity_inlet" takes its volume fraction from [water] level, which is not given')
edit_at("half_model_without_symmetry_at_y_lo", "mass = 4.6842", "mass = 4.6842\nhalf_model = true", "half_model",
        'body.half_model: = true needs [boundary] y_lo = "symmetry"',
        base=replace(BASE, 'x_lo = "velocity_inlet"', 'x_lo = "velocity_inlet"\ny_lo = "wall_free_slip"'))
edit_at("half_model_domain_not_at_y_0", "mass = 4.6842", "mass = 4.6842\nhalf_model = true", "half_model",
        "body.half_model: = true needs the domain to start at the symmetry plane y = 0, not at grid.y.lo = 0.01",
        base=replace(BASE, "lo = 0.0\nhi = 0.01", "lo = 0.01\nhi = 0.02"))
edit_at("body_crosses_the_domain_side", "position = [0.0, 0.0, 0.01]", "position = [0.15, 0.0, 0.01]", "position = [0.15",
        'body.position: the wedge spans x = [0.05, 0.25], z = [0.01, 0.046397], which leaves the domain\'s x = [-0.2, 0.2] through x_hi ("velocity_inlet")')
edit_at("body_crosses_the_domain_top", "position = [0.0, 0.0, 0.01]", "position = [0.0, 0.0, 0.08]", "position = [0.0, 0.0, 0.08]",
        "body.position: the wedge spans x = [-0.1, 0.1], z = [0.08, 0.116397], which leaves the domain's z = [-0.2, 0.1] "
        'through z_hi ("pressure_outlet")')
edit_at("body_wholly_outside_the_domain", "position = [0.0, 0.0, 0.01]", "position = [0.0, 0.0, 1.0]", "position = [0.0, 0.0, 1.0]",
        "body.position: the wedge spans x = [-0.1, 0.1], z = [1, 1.0364], wholly outside the domain's z = [-0.2, 0.1]")
HALF = replace(replace(BASE, "lo = -0.2\nhi = 0.2\ncells = 40", "lo = 0.0\nhi = 0.2\ncells = 20"),
               'x_lo = "velocity_inlet"', 'x_lo = "symmetry"')
HALF = replace(HALF, "mass = 4.6842", "mass = 2.3421")
edit_at("symmetry_plane_off_the_keel", "position = [0.0, 0.0, 0.01]", "position = [0.02, 0.0, 0.01]", "position = [0.02",
        "body.position: the wedge spans x = [-0.08, 0.12], z = [0.01, 0.046397], across the symmetry side x_lo (x = 0), "
        "so it is a half model, but its keel is at x = 0.02, off the plane", base=HALF)
edit_at("symmetry_plane_through_an_asymmetric_wedge", 'type = "wedge"\ndeadrise_deg = 20.0\nhalf_width = 0.1',
        'type = "asymmetric_wedge"\nbeta_left_deg = 20.0\nbeta_right_deg = 40.0\nheight = 0.03', "position =",
        "body.position: the asymmetric_wedge spans x = [-0.0824243, 0.0357526], z = [0.01, 0.04], across the symmetry side "
        "x_lo (x = 0), but the asymmetric_wedge is not symmetric about that plane", base=HALF)
edit_at("symmetry_plane_through_a_pitched_wedge", "mass = 2.3421", "mass = 2.3421\npitch_deg = 10.0", "position =",
        "body.position: the wedge spans x = [-0.104801, 0.0921605], z = [0.01, 0.0632089], across the symmetry side x_lo "
        "(x = 0), but the pitched wedge is not symmetric about that plane", base=HALF)

# ---- STL bodies (the files are written below).
# The message is "NAME.toml:LINE: body.file: PATH: rest" with PATH joined to the case's folder
# (absolute when the test gives the case by its absolute path): the fragment is "PATH: rest" with
# PATH as written in the case, the end of the joined one.
for name, path, rest in [
    ("stl_empty_file", "stl/empty.stl", "the STL file is empty"),
    ("stl_truncated_binary_with_solid_header", "stl/truncated_binary_with_solid_header.stl",
     "a binary STL whose size does not match its header: 12 triangles need 84 + 50 x 12 = 684 bytes, the file has 334 bytes (truncated?)"),
    ("stl_header_claims_more_triangles", "stl/header_claims_more_triangles.stl",
     "a binary STL whose size does not match its header: 1000 triangles need 84 + 50 x 1000 = 50084 bytes, the file has 684 bytes (truncated?)"),
    ("stl_binary_nan_vertex", "stl/binary_nan_vertex.stl", "triangle 3 has a non-finite coordinate"),
    ("stl_binary_garbage_after_solid", "stl/binary_garbage_after_solid.stl",
     "not an STL file: binary data (byte 8) in 25 bytes, shorter than a binary STL's 84-byte header"),
    ("stl_not_an_stl", "stl/not_an_stl.stl", "not an STL file: neither ASCII (starting with 'solid', not 'hello,')"),
    ("stl_surface_not_closed", "stl/surface_not_closed.stl", "the surface is not closed: 3 edge(s)"),
    ("stl_zero_area_triangles_only", "stl/zero_area_triangles_only.stl",
     "the STL file has no (non-degenerate) triangles (12 had two equal vertices and were left out)"),
    ("stl_overlapping_solids", "stl/overlapping_solids.stl", "the surface holds solids that overlap"),
    ("stl_file_missing", "stl/does_not_exist.stl", "cannot open the STL file"),
    ("stl_file_is_a_folder", "stl", "is a folder, not an STL file"),
]:
    text = replace(STL_BASE, 'file = "stl/cube.stl"', f'file = "{path}"')
    case(name, text, f"{path}: {rest}")
# The ASCII reader's messages carry the STL file's line too: PATH:LINE: ...
for name, path, rest in [
    ("stl_ascii_missing_endsolid", "stl/ascii_missing_endsolid.stl", f"{1 + 12 * 7}: the file ends without 'endsolid'"),
    ("stl_ascii_bad_number", "stl/ascii_bad_number.stl", "4: '1.0.0' is not a finite number"),
    ("stl_ascii_unexpected_word", "stl/ascii_unexpected_word.stl", "2: unexpected 'facette'"),
    ("stl_ascii_four_vertices", "stl/ascii_four_vertices.stl", "7: a facet with more than 3 vertices"),
]:
    text = replace(STL_BASE, 'file = "stl/cube.stl"', f'file = "{path}"')
    case(name, text, f"{path}:{rest}")
text = replace(STL_BASE, 'file = "stl/cube.stl"', 'file = "stl/encloses_the_whole_domain.stl"')
case("stl_encloses_the_whole_domain", text, "stl/encloses_the_whole_domain.stl encloses the whole domain (every cell is inside it)")
edit("stl_outside_the_grid", 'file = "stl/cube.stl"', 'file = "stl/outside_the_grid.stl"',
     "stl_outside_the_grid.toml: [body] lies outside the grid (no cut cells): check body.position and the units of ",
     base=STL_BASE)
edit_at("stl_file_key_typo", 'file = "stl/cube.stl"', 'stl_file = "stl/cube.stl"', "stl_file",
        "body.stl_file: unknown key; did you mean file?", base=STL_BASE)


# ---- STL files.
def cube(lo, hi):
    """12 triangles of the box [lo, hi]^3, counter-clockwise seen from outside."""
    v = [(hi[0] if m & 1 else lo[0], hi[1] if m & 2 else lo[1], hi[2] if m & 4 else lo[2]) for m in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for q in quads:
        tris.append((v[q[0]], v[q[1]], v[q[2]]))
        tris.append((v[q[0]], v[q[2]], v[q[3]]))
    return tris


def ascii_stl(tris, name="cube", end=True):
    out = [f"solid {name}"]
    for t in tris:
        out += ["  facet normal 0 0 0", "    outer loop"]
        out += [f"      vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in t]
        out += ["    endloop", "  endfacet"]
    if end:
        out.append(f"endsolid {name}")
    return "\n".join(out) + "\n"


def binary_stl(tris, header=b"binary cube", count=None):
    data = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        data += struct.pack("<3f", 0, 0, 0)
        for p in t:
            data += struct.pack("<3f", *p)
        data += struct.pack("<H", 0)
    return data


CUBE = cube((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05))
stl_files = {
    "empty.stl": b"",
    "truncated_binary_with_solid_header.stl": binary_stl(CUBE, b"solid cube exported as binary")[:334],
    "header_claims_more_triangles.stl": binary_stl(CUBE, b"binary cube", count=1000),
    "binary_nan_vertex.stl": binary_stl(CUBE[:3] + [((math.nan, 0.0, 0.0),) + CUBE[3][1:]] + CUBE[4:]),
    "binary_garbage_after_solid.stl": b"solid x\n\0\1\2\3\4\5\6\7garbage\xff\xfe",
    "ascii_missing_endsolid.stl": ascii_stl(CUBE, end=False).encode(),
    "ascii_bad_number.stl": ascii_stl(CUBE).replace("vertex -0.05 -0.05 -0.05", "vertex 1.0.0 -0.05 -0.05", 1).encode(),
    "ascii_unexpected_word.stl": ascii_stl(CUBE).replace("  facet normal", "  facette normal", 1).encode(),
    "ascii_four_vertices.stl": ascii_stl(CUBE).replace("    endloop", "      vertex 0 0 0\n    endloop", 1).encode(),
    "not_an_stl.stl": b"hello, this is not an STL file\n",
    "surface_not_closed.stl": ascii_stl(CUBE[:-1]).encode(),
    "zero_area_triangles_only.stl": ascii_stl([(t[0], t[0], t[1]) for t in CUBE]).encode(),
    "overlapping_solids.stl": ascii_stl(cube((-0.1, -0.1, -0.1), (0.03, 0.03, 0.03)) +
                                        cube((-0.03, -0.03, -0.03), (0.1, 0.1, 0.05)), "two_cubes").encode(),
    "encloses_the_whole_domain.stl": ascii_stl(cube((-1, -1, -1), (1, 1, 1)), "tank").encode(),
    "outside_the_grid.stl": ascii_stl(cube((2.0, 2.0, 2.0), (2.1, 2.1, 2.1))).encode(),
}


def main():
    for entry in os.listdir(HERE):
        if entry.endswith((".toml", ".expect")):
            os.remove(os.path.join(HERE, entry))
    shutil.rmtree(os.path.join(HERE, "stl"), ignore_errors=True)
    shutil.rmtree(os.path.join(HERE, "valid"), ignore_errors=True)
    os.makedirs(os.path.join(HERE, "stl"))
    os.makedirs(os.path.join(HERE, "valid", "stl"))
    for name, (text, fragment) in sorted(cases.items()):
        assert fragment and "\n" not in fragment, name
        header = f"# Bad-input corpus (make_corpus.py): {name.replace('_', ' ')}.\n"
        # The header line shifts every line by one: fragments with a line number are recomputed.
        body = header + text
        prefix, _, after = fragment.partition(":")
        line, _, rest = after.partition(":")
        if prefix == name + ".toml" and line.isdigit():
            fragment = f"{prefix}:{int(line) + 1}:{rest}"
        with open(os.path.join(HERE, name + ".toml"), "w", newline="\n") as f:
            f.write(body)
        with open(os.path.join(HERE, name + ".expect"), "w", newline="\n") as f:
            f.write(fragment + "\n")
    for name, data in stl_files.items():
        with open(os.path.join(HERE, "stl", name), "wb") as f:
            f.write(data)
    with open(os.path.join(HERE, "valid", "wedge.toml"), "w", newline="\n") as f:
        f.write(BASE)
    with open(os.path.join(HERE, "valid", "stl_cube.toml"), "w", newline="\n") as f:
        f.write(STL_BASE)
    with open(os.path.join(HERE, "valid", "stl", "cube.stl"), "w", newline="\n") as f:
        f.write(ascii_stl(CUBE))
    print(f"{len(cases)} cases, {len(stl_files)} STL files")


if __name__ == "__main__":
    main()
