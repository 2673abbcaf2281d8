"""The embedded run store (SQLite): runs, channels, time logs, events and surveys."""

from drillsim.store.sqlite import RunStore, RunWriter, StoreError

__all__ = ["RunStore", "RunWriter", "StoreError"]
