<!-- The paper's Figure 7: "Oh, really? I like it very much." with a full
     surprise display from 0 for 2 s and a full happiness display from 1 s
     for 3 s. The funneler of "v" in "very" (about 1.4 s) inhibits the smile,
     which starts releasing Dmin- earlier and comes back after the sentence.
     Typographic quotes as copied from the PDF; the paper's rule (the
     default is the graded one, docs/engine.md). -->
<CONFIG resolution="paper"/>
<PHONEME time=“0” text=“Oh, really? I like it very much.” />
<EMOTIONDISPLAY time=“0” duration=“2.0” Surprise=“1” />
<EMOTIONDISPLAY time=“1” duration=“3.0” Happiness=“1” />
