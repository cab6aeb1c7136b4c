#pragma once
// Images between rendeq and numpy (docs/python.md, "Images"): an Image moved into a numpy array
// without a copy (the array owns it), and a numpy array H x W x 3 copied into an Image; and the
// library's JSON documents as Python objects.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include "rendeq/film/image.hpp"

namespace rendeq::python {

namespace py = pybind11;

static_assert(sizeof(Color) == 3 * sizeof(float), "numpy views an Image's pixels as H x W x 3 float32");

// The pixels of `img` as a float32 array H x W x 3 that owns them (zero copy).
inline py::array_t<float> to_numpy(Image&& img) {
  auto* owned = new Image(std::move(img));
  py::capsule owner(owned, [](void* p) { delete static_cast<Image*>(p); });
  const py::ssize_t h = owned->height, w = owned->width, f = sizeof(float);
  return py::array_t<float>({h, w, py::ssize_t(3)}, {w * 3 * f, 3 * f, f},
                            reinterpret_cast<float*>(owned->px.data()), owner);
}

// A copy of an H x W x 3 array (any real dtype, converted to float32); `what` names it in errors.
inline Image from_numpy(const py::handle& obj, const std::string& what) {
  auto arr = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr) throw py::type_error(what + ": expected an array of shape (H, W, 3), got " +
                                 std::string(py::str(py::type::of(obj))));
  if (arr.ndim() != 3 || arr.shape(2) != 3 || arr.shape(0) < 1 || arr.shape(1) < 1)
    throw py::value_error(what + ": expected an array of shape (H, W, 3), got shape " +
                          std::string(py::str(py::getattr(arr, "shape"))));
  Image img(int(arr.shape(1)), int(arr.shape(0)));
  std::memcpy(img.px.data(), arr.data(), img.px.size() * sizeof(Color));
  return img;
}

// A JSON document as the dicts, lists, strings, numbers, bools and None that json.loads of its text
// gives (non-finite numbers as None, as nlohmann::json writes them: null).
inline py::object to_python(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::boolean: return py::bool_(j.get<bool>());
    case T::number_integer: return py::int_(j.get<std::int64_t>());
    case T::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case T::number_float: {
      const double d = j.get<double>();
      return std::isfinite(d) ? py::object(py::float_(d)) : py::object(py::none());
    }
    case T::string: return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return l;
    }
    case T::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: return py::none();  // null (and the binary and discarded values rendeq never makes)
  }
}

}  // namespace rendeq::python
