<!-- Flat ground (z = 0) and nothing else. -->
<scene>
</scene>
