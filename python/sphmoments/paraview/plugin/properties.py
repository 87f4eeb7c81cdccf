"""The ParaView filters' panel: the property declarations of the two filters, with the names
and defaults of names.py.

Imported by the plugin file (sphmoments_filters.py) inside ParaView; needs ParaView's
``paraview.util.vtkAlgorithm``.
"""

from xml.sax.saxutils import escape, quoteattr

from paraview.util.vtkAlgorithm import smdomain, smproperty

from .names import (
    AUTO,
    CLASSIFY_DEFAULTS,
    DEFAULT_KERNEL,
    DEFAULT_SURFACE_METHOD,
    KERNELS,
    NONE,
    SURFACE_METHODS,
)

# ---------------------------------------------------------------------------------------------
# Property declarations. ParaView orders a Python proxy's properties by method name, so the
# setters are named P01..., P02..., in the order they appear in the panel.


def documentation(text):
    """A <Documentation> element for a property or an input."""
    return smdomain.xml("<Documentation>%s</Documentation>" % escape(text))


def enum(entries):
    rows = "".join(
        "<Entry value=%s text=%s/>" % (quoteattr(str(v)), quoteattr(t)) for v, t in entries
    )
    return smdomain.xml('<EnumerationDomain name="enum">%s</EnumerationDomain>' % rows)


def array_list(none_string, input_name="Input"):
    return smdomain.xml(
        '<ArrayListDomain name="array_list" attribute_type="Scalars" none_string=%s>'
        '<RequiredProperties><Property name=%s function="Input"/></RequiredProperties>'
        "</ArrayListDomain>" % (quoteattr(none_string), quoteattr(input_name))
    )


def make_setter(command, key, convert):
    """The proxy method `command` that stores its converted value as option `key`."""

    def setter(self, *values):
        value = convert(*values)
        if self._options.get(key) != value:
            self._options[key] = value
            self.Modified()

    setter.__name__ = command
    return setter


class Props:
    """Collects the decorated setters of one filter class, in panel order."""

    def __init__(self):
        self.methods = {}

    def _add(self, name, key, convert, decorators):
        command = "P%02dSet%s" % (len(self.methods) + 1, name)
        f = make_setter(command, key, convert)
        for d in reversed(decorators):
            f = d(f)
        self.methods[command] = f

    def integer(self, name, label, key, default, doc, domain=None, advanced=False):
        decorators = [
            smproperty.intvector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=1,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            )
        ]
        if domain is not None:
            decorators.append(domain)
        decorators.append(documentation(doc))
        self._add(name, key, int, decorators)

    def boolean(self, name, label, key, default, doc, advanced=False):
        self.integer(
            name, label, key, int(default), doc, smdomain.xml('<BooleanDomain name="bool"/>'),
            advanced,
        )

    def double(self, name, label, key, default, doc, advanced=False, n=1):
        decorators = [
            smproperty.doublevector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=n,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            ),
            documentation(doc),
        ]
        convert = float if n == 1 else (lambda *v: tuple(float(x) for x in v))
        self._add(name, key, convert, decorators)

    def string(self, name, label, key, default, doc, domain=None, advanced=False):
        decorators = [
            smproperty.stringvector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=1,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            )
        ]
        if domain is not None:
            decorators.append(domain)
        decorators.append(documentation(doc))
        self._add(name, key, str, decorators)


def shared_properties(p):
    p.integer(
        "Dimension", "Dimension", "dimension", 2,
        "Spatial dimension: 2 (the points' x, y; or x, z when every y is 0 and some z is not, "
        "as the command line reads 2D DualSPHysics output) or 3 (x, y, z).",
        enum([(2, "2"), (3, "3")]),
    )
    p.integer(
        "Kernel", "Kernel", "kernel", DEFAULT_KERNEL,
        "Kernel shape (sphmoments kernels lists α_d and c_K of each).",
        enum(list(enumerate(KERNELS))),
    )
    p.double(
        "SupportRadius", "Support Radius", "h", 0.0,
        "Kernel support radius h in the length unit of the points (W = 0 for r >= h; codes "
        "with support k·h_s pass h = k·h_s). Ignored when a Smoothing Length Array is chosen.",
    )
    p.string(
        "SmoothingLengthArray", "Smoothing Length Array", "smoothing_length_array", NONE,
        "Point array holding a smoothing length h_s per particle (length): the support radius "
        "of particle a is h_a = F·h_s,a (F: Support Factor) and every pair uses "
        "(h_a + h_b)/2. The Boundary input needs the same array.",
        array_list(NONE),
    )
    p.double(
        "SupportFactor", "Support Factor", "support_factor", 0.0,
        "F = support radius / smoothing length (dimensionless; 2 for the cubic spline and "
        "Wendland kernels of DualSPHysics, pysph and SPHinXsys, 3 for pysph's quintic spline "
        "and Gaussian, 1 when the array is the support radius itself). Required with a "
        "Smoothing Length Array.",
    )
    p.string(
        "VolumeArray", "Volume Array", "volume_array", AUTO,
        "Point array holding the particle volume V (length^dim). (auto): an array named "
        "volume, vol or VolumetricMeasure (any case), else Mass Array / Density Array.",
        array_list(AUTO),
    )
    p.string(
        "MassArray", "Mass Array", "mass_array", AUTO,
        "Point array holding the particle mass m; V = m/ρ. (auto): mass, Mass or m.",
        array_list(AUTO),
    )
    p.string(
        "DensityArray", "Density Array", "density_array", AUTO,
        "Point array holding the density ρ (mass/length^dim). (auto): density, rho, Rhop or "
        "dens (any case).",
        array_list(AUTO),
    )
    p.double(
        "Volume", "Volume", "volume", 0.0,
        "Volume V (length^dim) of every particle, used only when the data has no volume (or "
        "mass and density) array; 0: none.",
    )
    p.string(
        "BoundaryTagArray", "Boundary Tag Array", "tag_array", NONE,
        "Point array marking boundary (wall) particles of the input: the rows whose value is "
        "one of Boundary Tag Values complete the kernel supports of the others and get NaN "
        "diagnostics and 0 flags.",
        array_list(NONE),
    )
    p.string(
        "BoundaryTagValues", "Boundary Tag Values", "tag_values", "1",
        "Comma-separated values of the Boundary Tag Array that mark boundary particles (e.g. "
        "1, or 0,1; compared as numbers).",
    )
    p.string(
        "PeriodicAxes", "Periodic Axes", "periodic_axes", "none",
        "Comma-separated periodic axes (x, y, z), e.g. x or x,y; empty: none. Particles within "
        "h of one end of the Periodic Domain are neighbours of those at the other end. none: no "
        "periodic axis.",
        advanced=True,
    )
    p.double(
        "PeriodicDomain", "Periodic Domain", "periodic_domain", [0.0] * 6,
        "xmin xmax ymin ymax zmin zmax (length) of the periodic domain; only the ranges of the "
        "Periodic Axes are used, and every particle must lie inside them.",
        advanced=True,
        n=6,
    )
    p.boolean(
        "Force", "Force", "force", 0,
        "Run even when h gives far more neighbours than SPH uses (more than 10^3 per particle "
        "in 2D, 10^4 in 3D: usually h or the points in the wrong unit).",
        advanced=True,
    )


def moments_properties(cls):
    p = Props()
    shared_properties(p)
    p.boolean(
        "Cheap", "Cheap", "cheap", 0,
        "Also compute det_err_con of the cheap matrix M_con (∇W ≈ −(c_K/h²) r W, the "
        "paper's Eq. 13).",
    )
    for name, f in p.methods.items():
        setattr(cls, name, f)
    return cls


def classify_properties(cls):
    p = Props()
    shared_properties(p)
    p.integer(
        "SurfaceMethod", "Surface Method", "surface_method", DEFAULT_SURFACE_METHOD,
        "Free-surface detector: paper (diagonal of the first-order block against its median), "
        "marrone (Marrone et al. 2010, λ_min and scan region) or both (surface where both "
        "agree; both sets of columns are written).",
        enum(list(enumerate(SURFACE_METHODS))),
    )
    p.double(
        "SurfaceDrop", "Surface Drop", "surface_drop", CLASSIFY_DEFAULTS["surface_drop"],
        "Paper's method: surface when min_i M[1+i][1+i] < (1 − drop)·median (dimensionless).",
        advanced=True,
    )
    p.double(
        "LambdaCandidate", "Lambda Candidate", "lambda_candidate",
        CLASSIFY_DEFAULTS["lambda_candidate"],
        "Marrone: candidate threshold on λ_min (dimensionless; the published value is 0.75).",
        advanced=True,
    )
    p.double(
        "LambdaIsolated", "Lambda Isolated", "lambda_isolated",
        CLASSIFY_DEFAULTS["lambda_isolated"],
        "Marrone: λ_min at or below which a particle is surface without the scan test.",
        advanced=True,
    )
    p.double(
        "ResolutionDrop", "Resolution Drop", "resolution_drop",
        CLASSIFY_DEFAULTS["resolution_drop"],
        "Low resolution when the truncation-corrected neighbour ratio is below 1 − drop.",
        advanced=True,
    )
    p.double(
        "CoarsenMargin", "Coarsen Margin", "coarsen_margin", CLASSIFY_DEFAULTS["coarsen_margin"],
        "Coarsen only particles whose resolution and uniformity diagnostics stay below this "
        "fraction (0 to 1) of the distance from the bulk median to their flag's threshold.",
        advanced=True,
    )
    for name, f in p.methods.items():
        setattr(cls, name, f)
    return cls
