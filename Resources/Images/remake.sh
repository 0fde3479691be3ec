#!/usr/bin/env bash
# Renders the README's and the user guide's pictures again with the programs of a build, so that
# they show what the programs draw today. The real-data pictures need ../shared/data (skipped
# without it). The viewer's screenshots and the ParaView one are made by hand (docs/UserGuide.md).
#
#   bash Resources/Images/remake.sh [BUILD_DIR] [OUT_DIR]   # defaults: build, Resources/Images
set -euo pipefail
build=${1:-build}
out=${2:-Resources/Images}
render="$build/bin/segrc_render --quiet"
phantom="$build/pictures-phantom"
mkdir -p "$out"
"$build/bin/segrc_phantom" --output "$phantom" > /dev/null

# The built-in phantom, 384x384, the anterior view framing what is drawn.
P="--phantom $phantom --size 384x384"
$render $P --output "$out/deep.png"
$render $P --mode superficial --tube-factor 2 --output "$out/superficial-tubes-x2.png"
$render $P --hide-subtree 3 --output "$out/subtree-3-hidden.png"
O="$P --focus organ --hide kidney,tumour --hide-subtree 1"
$render $O --output "$out/organ-margin-0.png"
$render $O --margin 4 --output "$out/organ-margin-4.png"
$render $O --margin 4 --show-margin --output "$out/organ-shell-hatched.png"
$render $O --margin 4 --output "$out/organ-shell-plain.png"
$render $O --mode superficial --sampling exact --output "$out/superficial-exact.png"
$render $O --mode superficial --sampling step --step 0.4 --output "$out/superficial-step.png"
$render $P --size 320x320 --focus kidney --hide organ,tumour --hide-subtree 1 \
  --output "$out/kidney-deep-span.png"
$render $P --size 320x320 --focus kidney --hide organ,tumour --hide-subtree 1 --deep gated \
  --output "$out/kidney-deep-gated.png"
$render $P --size 320x320 --hide organ,kidney,tumour --output "$out/tubes-mip.png"
$render $P --size 320x320 --hide organ,kidney,tumour --depth-cue --output "$out/tubes-mip-depth-cued.png"

# Real data (docs/UserGuide.md#your-own-data-the-first-picture), 300x300.
D=${SEGRC_SHARED_DATA:-../shared/data}
if [ ! -d "$D" ]; then
  echo "remake.sh: no $D; the real-data pictures are left as they are"
  exit 0
fi
A="--image $D/vmtk_aorta/aorta.mha --threshold 1300 --threshold-keep largest --view superior --size 300x300"
$render $A --output "$out/aorta-segmented.png"
$render $A --mode block --output "$out/aorta-block.png"
$render $A --margin 3 --output "$out/aorta-margin-3.png"
M="--image $D/itksnap_mricrop/MRIcrop-orig.gipl.gz --labels $D/itksnap_mricrop/MRIcrop-seg.gipl.gz
   --label-names $D/itksnap_mricrop/MRIcrop-seg.label --view left --size 300x300"
$render $M --compositing alpha --output "$out/mricrop-alpha.png"
$render $M --hide corpus-callosum,caudates --output "$out/mricrop-mip.png"
$render --image "$D/tubetk_unc_mra/labels-002.nii.gz" \
  --tubes "$D/tubetk_unc_mra/VascularNetworkFixed-002.vtp" --tube-radius voxel --view superior \
  --size 300x300 --output "$out/unc-002-tubes.png"
$render --image "$D/vtkdata/headsq/quarter.nhdr" --size 300x300 --output "$out/headsq-block.png"
$render --image "$D/vtkdata/headsq/quarter.nhdr" --threshold 1150 --threshold-keep largest \
  --compositing alpha --size 300x300 --output "$out/headsq-threshold.png"
echo "remake.sh: pictures written to $out"
