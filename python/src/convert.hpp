// python/src/convert.hpp — C++ values to Python ones: JSON records to dicts, vectors to numpy
// arrays that own the vector's memory (no copy), lnss errors to the Python exceptions.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "lnss/core/huge_pages.hpp"

#include <cstdlib>
#include <new>
#include <type_traits>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

namespace lnss::python {
namespace py = pybind11;

//! A JSON value as Python objects (dict, list, str, int, float, bool, None); doubles are the
//! same doubles, so a dict compares equal to json.load of the file nlohmann wrote.
inline py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = toPython(it.value());
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(toPython(v));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

/*! A numpy array of `shape` over the vector's own buffer: the vector is moved into a capsule
 *  that the array keeps alive, so the data is never copied. */
template <class T>
py::array_t<T> ownedArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), owner);
}

template <class T>
py::array_t<T> ownedArray(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return ownedArray(std::move(v), {n});
}

/*! An uninitialised array of n T (trivially copyable) for a large table the caller fills at
 *  once, on huge pages (core/huge_pages.hpp: 64 page faults per 128 MiB instead of 32 768, on
 *  the 2-core VM of docs/python.md most of the conversion time of a 61-day schedule). Freed
 *  with the array. */
template <class T>
py::array_t<T> hugeArray(std::size_t n) {
  static_assert(std::is_trivially_copyable_v<T>);
  void* p = allocateHuge(n * sizeof(T));
  py::capsule owner(p, [](void* q) { freeHuge(q); });
  return py::array_t<T>({static_cast<py::ssize_t>(n)}, static_cast<T*>(p), owner);
}

}  // namespace lnss::python
