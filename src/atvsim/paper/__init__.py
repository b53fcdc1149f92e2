"""Reproduction of the seed paper's figures and the record of its discrepancies."""

from .figures import FIGURES, fig5_data, fig6_data, fig7_data, reproduce

__all__ = ["FIGURES", "fig5_data", "fig6_data", "fig7_data", "reproduce"]
