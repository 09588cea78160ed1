// The extension module adcc._adcc; the package adcc (python/adcc/__init__.py) re-exports it.
#include "bindings.h"

PYBIND11_MODULE(_adcc, m) {
  m.doc() = "adcc: adaptive dynamic collision checking (Schwarzer, Saha, Latombe 2005), in process and remote";
  adcc::python::BindCommon(m);
  adcc::python::BindLocal(m);
  adcc::python::BindRemote(m);
  adcc::python::BindWorld(m);
  adcc::python::BindPlan(m);
}
