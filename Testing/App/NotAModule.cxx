// A shared library without the module entry points.
extern "C" int segrc_something_else()
{
  return 1;
}
