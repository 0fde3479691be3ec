int extra_unused()
{
  return 0;
}
