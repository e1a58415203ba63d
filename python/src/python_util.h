// Shared pieces of the Python bindings: JSON to Python objects, the exception mapping, the
// progress bridge with Ctrl-C, array conversions, and the Grid and Run classes.
#pragma once

#include <Python.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "common/progress.h"

namespace frdp::python {
namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int64Array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
using Uint8Array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

template <typename T>
std::vector<T> ToVector(const py::array_t<T, py::array::c_style | py::array::forcecast>& a) {
  return std::vector<T>(a.data(), a.data() + a.size());
}

/// A JSON document as Python dicts, lists, numbers, strings, None.
py::object ToPython(const nlohmann::json& j);

/// UserError (and Cancelled without a pending Python error) → ValueError with frdp's message.
void RegisterExceptions(py::module_& m);

/// Runs `body(progress)` with the GIL released. The progress reports go to `report(phase,
/// done, total, detail, finished)` (None: nowhere) with the GIL held; a pending signal
/// (Ctrl-C) or an exception from `report` stops the run and is re-raised here.
template <typename Body>
auto WithProgress(const py::object& report, Body&& body) {
  PyObject *type = nullptr, *value = nullptr, *trace = nullptr;
  Progress::Observer observer = [&](const std::string& phase, long long done, long long total,
                                    const std::string& detail, bool finished) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Fetch(&type, &value, &trace);
      return true;
    }
    if (report.is_none()) return false;
    try {
      report(phase, done, total, detail, finished);
    } catch (py::error_already_set& e) {
      e.restore();
      PyErr_Fetch(&type, &value, &trace);
      return true;
    }
    return false;
  };
  Progress progress(observer);
  try {
    py::gil_scoped_release release;
    return body(progress);
  } catch (const Cancelled&) {
    if (type == nullptr) throw;
    PyErr_Restore(type, value, trace);
    throw py::error_already_set();
  }
}

void BindGrid(py::module_& m);
void BindRun(py::module_& m);
void BindControl(py::module_& m);

}  // namespace frdp::python
