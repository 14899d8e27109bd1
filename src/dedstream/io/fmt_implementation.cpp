// fmt's out-of-line part, compiled once into the library (as toml++'s is, io/toml_implementation.cpp): the
// program does not load Debian's libfmt.so, which would bring libstdc++.so back (DEDSTREAM_STATIC_RUNTIME), and
// the other files do not compile it each (fmt header-only made the build 40 % longer). format-inl.h defines the
// non-template functions; the templates format.h declares extern, and those it calls, are instantiated here for
// char, the only character type dedstream formats.
#include <fmt/format-inl.h>

FMT_BEGIN_NAMESPACE
namespace detail {
template FMT_API auto dragonbox::to_decimal(float x) noexcept -> dragonbox::decimal_fp<float>;
template FMT_API auto dragonbox::to_decimal(double x) noexcept -> dragonbox::decimal_fp<double>;
template FMT_API locale_ref::locale_ref(const std::locale& loc);
template FMT_API auto locale_ref::get<std::locale>() const -> std::locale;
template FMT_API auto thousands_sep_impl(locale_ref) -> thousands_sep_result<char>;
template FMT_API auto decimal_point_impl(locale_ref) -> char;
template FMT_API void buffer<char>::append(const char*, const char*);
template FMT_API void vformat_to(buffer<char>&, string_view, basic_format_args<FMT_BUFFER_CONTEXT(char)>, locale_ref);
}  // namespace detail
FMT_END_NAMESPACE
