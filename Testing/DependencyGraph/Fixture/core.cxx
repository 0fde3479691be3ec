int core_unused()
{
  return 0;
}
