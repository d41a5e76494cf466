"""Old class names kept as deprecated aliases of the classes that replaced them."""

import warnings


class RenamedClass(type):
    """Metaclass of an old name kept as a subclass of its new class: ``isinstance`` and
    ``issubclass`` against the old name hold for every instance and subclass of the new one,
    so scripts that test against the old name keep working."""

    def __instancecheck__(cls, obj: object) -> bool:
        return isinstance(obj, cls.__bases__[0])

    def __subclasscheck__(cls, sub: type) -> bool:
        return issubclass(sub, cls.__bases__[0])


def warn_renamed(old: str, new: str) -> None:
    """The ``DeprecationWarning`` of building a class under its old name ``old``."""
    warnings.warn(
        f"hisrl.{old} is deprecated: it is hisrl.{new} now (it runs the half car and the full car)",
        DeprecationWarning,
        stacklevel=3,
    )
