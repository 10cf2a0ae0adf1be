import pytest

from topocli.search import kernel


@pytest.fixture(params=["jit", "aot"])
def kernel_kind(request, monkeypatch):
    """Each test twice: with numba's JIT as the only compiled kernel (``TOPOCLI_KERNEL=jit``),
    and with the AOT module (skipped when it is not built and current)."""
    monkeypatch.setattr(kernel, "_loaded", {})
    if request.param == "jit":
        monkeypatch.setenv("TOPOCLI_KERNEL", "jit")
        assert not kernel.uses_aot()
    elif not kernel.uses_aot():
        pytest.skip("no current AOT kernel (run `make` or `python -m topocli.search.aot`)")
    return request.param
