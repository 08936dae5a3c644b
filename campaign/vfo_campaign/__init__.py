"""Validation campaigns of the VelocityFrictionObserver on Dask (docs/campaigns.md)."""
