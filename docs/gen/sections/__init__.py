"""The generator's sections, one module per page; importing this package registers them all."""

from . import answers, fit, howto, interop, maneuvers, performance, slopes, snow, steady, terramechanics, theory  # noqa: F401
