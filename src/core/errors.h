// facexfer — error hierarchy used at every library boundary.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace fx {

//! Root of every exception facexfer throws on purpose. `main` maps the subclasses to exit codes.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! A file could not be opened, read, written or renamed (the OS said no).
class IoError : public Error {
public:
  //! what() reads "<path>: <problem>".
  IoError(const std::string& path, const std::string& problem);
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

//! A file was readable but its content is malformed. Names the file and where (line or byte).
class ParseError : public Error {
public:
  //! `line` is 1-based for text formats; `byte_offset` is used for binary data. what() reads
  //! "<path>[:<line>][ (byte <offset>)]: <problem>".
  ParseError(const std::string& path, const std::string& problem, std::optional<std::int64_t> line,
             std::optional<std::int64_t> byte_offset = std::nullopt);
  const std::string& path() const { return path_; }
  std::optional<std::int64_t> line() const { return line_; }
  std::optional<std::int64_t> byte_offset() const { return byte_offset_; }

private:
  std::string path_;
  std::optional<std::int64_t> line_;
  std::optional<std::int64_t> byte_offset_;
};

//! Input that is well-formed but unusable for the requested operation (e.g. no faces left after
//! cleaning, expression with a different topology than the neutral).
class InvalidInputError : public Error {
public:
  using Error::Error;
};

//! A numerical stage failed (singular system, no convergence).
class SolverError : public Error {
public:
  using Error::Error;
};

//! No face could be found on a mesh (landmark detection gave up after trying its views).
class NoFaceError : public Error {
public:
  using Error::Error;
};

//! The offscreen renderer could not be created or failed (OSMesa/GL error).
class RenderError : public Error {
public:
  using Error::Error;
};

}  // namespace fx
