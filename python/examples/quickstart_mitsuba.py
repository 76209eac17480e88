import os
os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
import aniso.mitsuba
aniso.mitsuba.register()                             # aniso_takagi and aniso_ohira
bsdf = mi.load_dict({"type": "aniso_takagi", "a": 1.0, "b": 4.0, "c": 40.0, "metal": "steel"})
