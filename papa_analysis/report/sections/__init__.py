"""One module per part of the paper; each exposes ``STAGES``, in the paper's order."""
